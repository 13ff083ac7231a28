// The simulation: builds the ODE world from a model (bodies at their
// centres of mass, joints, SID elements, drives), steps it, finds the
// static equilibrium, and watches for divergence.
#include "sidcar/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

scSimOptions sc_sim_default_options(void) {
  scSimOptions o;
  memset(&o, 0, sizeof o);
  o.dt = 1e-4;
  o.gravity[2] = -9.81;
  o.quickstep = false;
  o.quickstep_iters = 50;
  o.settle_max_s = 30.0;
  o.settle_speed = 1e-6;
  o.accel_steps = 1;
  o.max_speed = 1e3;
  o.max_rate = 1e5;
  o.ground = false;
  o.slope_rad = 0.0;
  o.contact_mu = 1.0;
  o.contact_k = 1e7;
  o.contact_c = 1e4;
  return o;
}

void scs_pose_to_ode(const scPose *p, dBodyID b) {
  dBodySetPosition(b, p->p[0], p->p[1], p->p[2]);
  dQuaternion q = {p->q[0], p->q[1], p->q[2], p->q[3]};
  dBodySetQuaternion(b, q);
}

scPose scs_pose_from_ode(dBodyID b) {
  scPose p;
  const dReal *pos = dBodyGetPosition(b);
  const dReal *q = dBodyGetQuaternion(b);
  for (int i = 0; i < 3; ++i) p.p[i] = pos[i];
  for (int i = 0; i < 4; ++i) p.q[i] = q[i];
  return p;
}

// World pose of a body's frame (at its COM): the root link's zero pose
// shifted by the COM; for the world body, identity.
static scPose body_zero_pose(const scSim *s, int b) {
  const scBody *body = &s->model->body[b];
  scPose com = sc_pose_identity();
  for (int i = 0; i < 3; ++i) com.p[i] = body->com[i];
  return sc_pose_mul(&s->link_zero[body->root_link], &com);
}

// World pose of link l now.
scPose scs_link_world(const scSim *s, int l) {
  int b = s->model->link[l].body;
  if (!s->body[b]) return s->link_zero[l];
  scPose bp = scs_pose_from_ode(s->body[b]);
  return sc_pose_mul(&bp, &s->link_in_body[l]);
}

static void joint_damping_apply(void *element, double dt) {
  (void)dt;
  JointDamping *d = element;
  if (d->slider) {
    double x, v; // ODE's own slider rate leaves out the rotation terms
    sc_slider_frame_read(&d->slider_frame, &x, &v);
    dJointAddSliderForce(d->joint, -d->damping * v);
  } else
    dJointAddHingeTorque(d->joint, -d->damping * dJointGetHingeAngleRate(d->joint));
}

static int drive_of_joint(const scModel *m, int j) {
  for (int i = 0; i < m->ndrive; ++i)
    if (m->drive[i].joint == j) return i;
  return -1;
}

static bool build_bodies(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int b = 0; b < m->nbody; ++b) {
    const scBody *body = &m->body[b];
    if (body->is_world) continue;
    const char *name = m->link[body->root_link].name;
    if (!(body->mass > 0.0)) {
      sc_error_set(err, "%s: body '%s' has no mass: it cannot be simulated",
                   m->path, name);
      return false;
    }
    dMass mass;
    dMassSetParameters(&mass, body->mass, 0, 0, 0, body->inertia[0],
                       body->inertia[3], body->inertia[5], body->inertia[1],
                       body->inertia[2], body->inertia[4]);
    if (!dMassCheck(&mass)) {
      sc_error_set(err, "%s: body '%s': mass %g kg with an inertia that ODE "
                        "rejects (not positive definite)", m->path, name,
                   body->mass);
      return false;
    }
    s->body[b] = dBodyCreate(s->world);
    dBodySetMass(s->body[b], &mass);
    scPose p = body_zero_pose(s, b);
    scs_pose_to_ode(&p, s->body[b]);
  }
  for (int l = 0; l < m->nlink; ++l) {
    const scBody *body = &m->body[m->link[l].body];
    scPose com_inv = sc_pose_identity();
    for (int i = 0; i < 3; ++i) com_inv.p[i] = -body->com[i];
    s->link_in_body[l] = sc_pose_mul(&com_inv, &m->link[l].in_body);
  }
  return true;
}

dBodyID scs_link_body(const scSim *s, int link) {
  return link < 0 ? 0 : s->body[s->model->link[link].body];
}

static bool build_joints(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *jt = &m->joint[j];
    if (jt->type == SC_JOINT_FIXED || jt->type == SC_JOINT_FLOATING) continue;
    int d = drive_of_joint(m, j);
    dBodyID child = scs_link_body(s, jt->child), parent = scs_link_body(s, jt->parent);
    if (d >= 0) {
      if (!child) {
        sc_error_set(err, "%s:%d: drive on joint '%s': its child is fixed",
                     m->path, m->drive[d].line, jt->name);
        return false;
      }
      dBodySetKinematic(child);
      s->drive[d].joint = j;
      s->drive[d].body = child;
      continue;
    }
    const scPose *cw = &s->link_zero[jt->child];
    double axis[3];
    sc_quat_rotate(cw->q, jt->axis, axis);
    dJointID id = 0;
    switch (jt->type) {
    case SC_JOINT_REVOLUTE:
    case SC_JOINT_CONTINUOUS:
      id = dJointCreateHinge(s->world, s->joints);
      dJointAttach(id, child, parent);
      dJointSetHingeAnchor(id, cw->p[0], cw->p[1], cw->p[2]);
      dJointSetHingeAxis(id, axis[0], axis[1], axis[2]);
      if (jt->type == SC_JOINT_REVOLUTE && jt->has_limits &&
          jt->lower >= -M_PI && jt->upper <= M_PI) {
        dJointSetHingeParam(id, dParamLoStop, jt->lower);
        dJointSetHingeParam(id, dParamHiStop, jt->upper);
      }
      if (jt->friction > 0.0) {
        dJointSetHingeParam(id, dParamVel, 0.0);
        dJointSetHingeParam(id, dParamFMax, jt->friction);
      }
      break;
    case SC_JOINT_PRISMATIC:
      id = dJointCreateSlider(s->world, s->joints);
      dJointAttach(id, child, parent);
      dJointSetSliderAxis(id, axis[0], axis[1], axis[2]);
      if (jt->has_limits) {
        dJointSetSliderParam(id, dParamLoStop, jt->lower);
        dJointSetSliderParam(id, dParamHiStop, jt->upper);
      }
      if (jt->friction > 0.0) {
        dJointSetSliderParam(id, dParamVel, 0.0);
        dJointSetSliderParam(id, dParamFMax, jt->friction);
      }
      break;
    default:
      sc_error_set(err, "%s:%d: joint '%s': this joint type is not "
                        "simulated", m->path, jt->line, jt->name);
      return false;
    }
    s->joint_id[j] = id;
    if (jt->damping > 0.0) {
      JointDamping *jd = &s->damping[s->ndamping++];
      jd->joint = id;
      jd->slider = (jt->type == SC_JOINT_PRISMATIC);
      if (jd->slider) sc_slider_frame_init(&jd->slider_frame, id);
      jd->damping = jt->damping;
    }
  }
  return true;
}

static bool build_loops(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->nloop; ++i) {
    const scLoopJoint *lp = &m->loop[i];
    dBodyID b1 = scs_link_body(s, lp->link1), b2 = scs_link_body(s, lp->link2);
    if (b1 == b2) {
      sc_error_set(err, "%s:%d: loop '%s' joins a body to itself", m->path,
                   lp->line, lp->name);
      return false;
    }
    scPose base = lp->link1 < 0 ? sc_pose_identity() : s->link_zero[lp->link1];
    scPose fw = sc_pose_mul(&base, &lp->frame1);
    double axis[3];
    sc_quat_rotate(fw.q, lp->axis, axis);
    dJointID id = 0;
    switch (lp->type) {
    case SC_LOOP_REVOLUTE:
      id = dJointCreateHinge(s->world, s->joints);
      dJointAttach(id, b2, b1);
      dJointSetHingeAnchor(id, fw.p[0], fw.p[1], fw.p[2]);
      dJointSetHingeAxis(id, axis[0], axis[1], axis[2]);
      break;
    case SC_LOOP_SPHERICAL:
      id = dJointCreateBall(s->world, s->joints);
      dJointAttach(id, b2, b1);
      dJointSetBallAnchor(id, fw.p[0], fw.p[1], fw.p[2]);
      break;
    case SC_LOOP_PRISMATIC:
      id = dJointCreateSlider(s->world, s->joints);
      dJointAttach(id, b2, b1);
      dJointSetSliderAxis(id, axis[0], axis[1], axis[2]);
      break;
    case SC_LOOP_FIXED:
      id = dJointCreateFixed(s->world, s->joints);
      dJointAttach(id, b2, b1);
      dJointSetFixed(id);
      break;
    }
  }
  return true;
}

static bool build_elements(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->nsid; ++i) {
    const scJointSid *js = &m->sid[i];
    dJointID id = s->joint_id[js->joint];
    if (!id) {
      sc_error_set(err, "%s:%d: sidcar:sid '%s': joint '%s' is not "
                        "simulated as a hinge or slider", m->path, js->line,
                   js->name, m->joint[js->joint].name);
      return false;
    }
    if (!sc_axis_sid_init(&s->axis_sid[i], id, &js->params, js->offset, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:sid '%s'", m->path,
               js->line, js->name);
      sc_error_prefix(err, where);
      return false;
    }
    sc_force_registry_add_axis_sid(s->forces, js->name, &s->axis_sid[i]);
  }
  for (int i = 0; i < m->nbushing; ++i) {
    const scBushing *bu = &m->bushing[i];
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = scs_link_body(s, bu->link1);
    def.body2 = scs_link_body(s, bu->link2);
    if (def.body1 == def.body2) {
      sc_error_set(err, "%s:%d: bushing '%s' joins links of one rigid body",
                   m->path, bu->line, bu->name);
      return false;
    }
    if (!def.body2) { // keep the moving body second
      sc_error_set(err, "%s:%d: bushing '%s': link2 '%s' is fixed to the "
                        "world; put the moving link second", m->path,
                   bu->line, bu->name, m->link[bu->link2].name);
      return false;
    }
    // Frame 1 in body1's frame, or in the world for a fixed link1.
    scPose f1 = bu->frame1;
    if (bu->link1 >= 0) {
      scPose base = def.body1 ? s->link_in_body[bu->link1]
                              : s->link_zero[bu->link1];
      f1 = sc_pose_mul(&base, &bu->frame1);
    }
    scPose f2 = sc_pose_mul(&s->link_in_body[bu->link2], &bu->frame2);
    memcpy(def.pos1, f1.p, sizeof def.pos1);
    memcpy(def.quat1, f1.q, sizeof def.quat1);
    memcpy(def.pos2, f2.p, sizeof def.pos2);
    memcpy(def.quat2, f2.q, sizeof def.quat2);
    for (int c = 0; c < 6; ++c) def.channel[c] = &bu->channel[c];
    if (!sc_ode_bushing_init(&s->bushing[i], &def, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: bushing '%s'", m->path, bu->line,
               bu->name);
      sc_error_prefix(err, where);
      return false;
    }
    sc_force_registry_add_bushing(s->forces, bu->name, &s->bushing[i]);
  }
  for (int i = 0; i < s->ndamping; ++i)
    sc_force_registry_add(s->forces, "joint_damping", joint_damping_apply,
                          &s->damping[i], NULL, 0, NULL, NULL);
  return true;
}

scSim *sc_sim_create(const scModel *m, const scSimOptions *o, scError *err) {
  if (sc_model_blocks_run(m, err)) return NULL;
  if (!(o->dt > 0.0) || !isfinite(o->dt)) {
    sc_error_set(err, "time step must be > 0 (got %g)", o->dt);
    return NULL;
  }
  scSim *s = calloc(1, sizeof *s);
  if (!s) {
    sc_error_set(err, "out of memory");
    return NULL;
  }
  s->model = m;
  s->opt = *o;
  dInitODE2(0);
  s->world = dWorldCreate();
  s->joints = dJointGroupCreate(0);
  dWorldSetGravity(s->world, o->gravity[0], o->gravity[1], o->gravity[2]);
  if (o->erp > 0.0) dWorldSetERP(s->world, o->erp);
  if (o->cfm > 0.0) dWorldSetCFM(s->world, o->cfm);
  s->body = calloc((size_t)m->nbody, sizeof *s->body);
  s->link_in_body = calloc((size_t)m->nlink, sizeof *s->link_in_body);
  s->link_zero = calloc((size_t)m->nlink, sizeof *s->link_zero);
  s->joint_id = calloc((size_t)m->njoint + 1, sizeof *s->joint_id);
  s->axis_sid = calloc((size_t)m->nsid + 1, sizeof *s->axis_sid);
  s->bushing = calloc((size_t)m->nbushing + 1, sizeof *s->bushing);
  s->damping = calloc((size_t)m->njoint + 1, sizeof *s->damping);
  s->drive = calloc((size_t)m->ndrive + 1, sizeof *s->drive);
  if (s->opt.accel_steps < 1) s->opt.accel_steps = 1;
  s->vel_prev = calloc((size_t)m->nbody * (size_t)s->opt.accel_steps,
                       sizeof *s->vel_prev);
  s->acc = calloc((size_t)m->nbody, sizeof *s->acc);
  s->ext_torque = calloc((size_t)m->nbody + 1, sizeof *s->ext_torque);
  s->gear = calloc((size_t)m->ngear + 1, sizeof *s->gear);
  s->crank = calloc((size_t)m->ncrank_torque + 1, sizeof *s->crank);
  s->forces = sc_force_registry_create();
  if (!s->body || !s->link_in_body || !s->link_zero || !s->joint_id ||
      !s->axis_sid || !s->bushing || !s->damping || !s->drive ||
      !s->vel_prev || !s->acc || !s->ext_torque || !s->forces || !s->gear ||
      !s->crank) {
    sc_error_set(err, "out of memory");
    sc_sim_destroy(s);
    return NULL;
  }
  sc_model_link_poses_zero(m, s->link_zero);
  for (int i = 0; i < m->ndrive; ++i) s->drive[i].joint = m->drive[i].joint;
  if (!build_bodies(s, err) || !build_joints(s, err) || !build_loops(s, err) ||
      !build_elements(s, err) || !scs_build_collision(s, err) ||
      !scs_build_gears(s, err) || !scs_build_crank_torques(s, err) ||
      !scs_build_engines(s, err) || !scs_build_tires(s, err) ||
      !scs_build_clutches(s, err) || !scs_build_dampers(s, err) ||
      !scs_build_shafts(s, err) || !scs_build_brakes(s, err) ||
      !scs_build_vehicle(s, err)) {
    sc_sim_destroy(s);
    return NULL;
  }
  return s;
}

void sc_sim_destroy(scSim *s) {
  if (!s) return;
  scs_free_tires(s); // their geoms sit on bodies: before the world goes
  scs_collision_destroy(s);
  if (s->forces) sc_force_registry_destroy(s->forces);
  if (s->joints) dJointGroupDestroy(s->joints);
  if (s->world) {
    dWorldDestroy(s->world);
    dCloseODE();
  }
  free(s->body);
  free(s->link_in_body);
  free(s->link_zero);
  free(s->joint_id);
  free(s->axis_sid);
  free(s->bushing);
  free(s->damping);
  free(s->drive);
  free(s->vel_prev);
  free(s->acc);
  free(s->ext_torque);
  free(s->gear);
  free(s->crank);
  scs_free_engines(s);
  scs_free_clutches(s);
  scs_free_dampers(s);
  scs_free_shafts(s);
  scs_free_brakes(s);
  scs_free_vehicle(s);
  free(s->probe);
  free(s);
}

void sc_sim_set_sid_offset(scSim *s, int i, double offset) {
  if (i >= 0 && i < s->model->nsid && isfinite(offset))
    s->axis_sid[i].offset = offset;
}

int sc_sim_sid_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nsid; ++i)
    if (strcmp(s->model->sid[i].name, name) == 0) return i;
  return -1;
}

void sc_sim_set_drive(scSim *s, int i, double position, double rate) {
  if (i < 0 || i >= s->model->ndrive) return;
  s->drive[i].position = position;
  s->drive[i].rate = rate;
}

// Places a driven joint's child body at the prescribed position: child
// link = parent link * origin * motion(q), with the rate as its velocity.
// The parent is taken as not moving (a shaker on the ground, a bench).
static void apply_drive(scSim *s, const Drive *d) {
  const scModel *m = s->model;
  const scJoint *jt = &m->joint[d->joint];
  scPose parent = scs_link_world(s, jt->parent);
  scPose motion = sc_pose_identity();
  bool slide = (jt->type == SC_JOINT_PRISMATIC);
  if (slide) {
    for (int i = 0; i < 3; ++i) motion.p[i] = jt->axis[i] * d->position;
  } else {
    sc_quat_axis_angle(jt->axis, d->position, motion.q);
  }
  scPose origin = sc_pose_mul(&parent, &jt->origin);
  scPose child = sc_pose_mul(&origin, &motion);
  // The child link is its body's root: body frame = link * com.
  int b = m->link[jt->child].body;
  scPose com = sc_pose_identity();
  for (int i = 0; i < 3; ++i) com.p[i] = m->body[b].com[i];
  scPose bp = sc_pose_mul(&child, &com);
  scs_pose_to_ode(&bp, d->body);
  double axis_w[3];
  sc_quat_rotate(origin.q, jt->axis, axis_w);
  if (slide) {
    dBodySetLinearVel(d->body, axis_w[0] * d->rate, axis_w[1] * d->rate,
                      axis_w[2] * d->rate);
    dBodySetAngularVel(d->body, 0, 0, 0);
  } else {
    double w[3] = {axis_w[0] * d->rate, axis_w[1] * d->rate,
                   axis_w[2] * d->rate};
    double r[3] = {bp.p[0] - child.p[0], bp.p[1] - child.p[1],
                   bp.p[2] - child.p[2]};
    dBodySetAngularVel(d->body, w[0], w[1], w[2]);
    dBodySetLinearVel(d->body, w[1] * r[2] - w[2] * r[1],
                      w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]);
  }
}

void sc_sim_add_link_torque(scSim *s, int link, const double torque[3]) {
  if (!scs_link_body(s, link)) return;
  double *t = s->ext_torque[s->model->link[link].body];
  for (int i = 0; i < 3; ++i) t[i] += torque[i];
}

static void apply_external_torques(scSim *s) {
  for (int b = 0; b < s->model->nbody; ++b) {
    const double *t = s->ext_torque[b];
    if (s->body[b] && (t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0))
      dBodyAddTorque(s->body[b], t[0], t[1], t[2]);
  }
}

static void clear_external_torques(scSim *s) {
  memset(s->ext_torque, 0, (size_t)s->model->nbody * sizeof *s->ext_torque);
}

static bool check_state(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int b = 0; b < m->nbody; ++b) {
    if (!s->body[b]) continue;
    const dReal *p = dBodyGetPosition(s->body[b]);
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    const dReal *w = dBodyGetAngularVel(s->body[b]);
    double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    bool finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]) &&
                  isfinite(speed) && isfinite(rate);
    const char *name = m->link[m->body[b].root_link].name;
    if (!finite) {
      sc_error_set(err, "t = %.6g s: body '%s': the state is no longer "
                        "finite (the run diverged)", s->time, name);
      return false;
    }
    if (speed > s->opt.max_speed || rate > s->opt.max_rate) {
      sc_error_set(err, "t = %.6g s: body '%s' runs away (speed %.3g m/s, "
                        "rate %.3g rad/s): the run diverged", s->time, name,
                   speed, rate);
      return false;
    }
  }
  const scForceRegistry *r = s->forces;
  for (int i = 0; i < sc_force_registry_count(r); ++i) {
    for (int c = 0; c < sc_force_registry_channel_count(r, i); ++c) {
      const scChannel *ch = sc_force_registry_channel(r, i, c);
      if (!isfinite(ch->total) || !isfinite(ch->x)) {
        sc_error_set(err, "t = %.6g s: element '%s' channel %s: the force "
                          "is no longer finite (the run diverged)", s->time,
                     sc_force_registry_name(r, i),
                     sc_force_registry_channel_name(r, i, c));
        return false;
      }
    }
  }
  return true;
}

// Wall clock [s] for SimProfile.
static double prof_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Adds the time since *t0 to *sum and restarts *t0.
static void prof_lap(double *sum, double *t0) {
  double t = prof_now();
  *sum += t - *t0;
  *t0 = t;
}

static void world_step(scSim *s) {
  SimProfile *p = s->prof;
  double t0 = p ? prof_now() : 0.0;
  for (int i = 0; i < s->model->ndrive; ++i) apply_drive(s, &s->drive[i]);
  if (p) prof_lap(&p->drives, &t0);
  scs_collide(s);
  if (p) prof_lap(&p->collide, &t0);
  sc_force_registry_apply(s->forces, s->opt.dt);
  apply_external_torques(s);
  if (p) prof_lap(&p->forces, &t0);
  if (s->opt.quickstep) {
    dWorldSetQuickStepNumIterations(s->world, s->opt.quickstep_iters);
    dWorldQuickStep(s->world, s->opt.dt);
  } else {
    dWorldStep(s->world, s->opt.dt);
  }
  if (p) prof_lap(&p->step, &t0);
  scs_clutches_after_step(s);
  scs_brakes_after_step(s);
  scs_gears_after_step(s);
  if (p) prof_lap(&p->after, &t0);
  if (s->contacts) dJointGroupEmpty(s->contacts);
  if (p) prof_lap(&p->collide, &t0); // the contact joints' removal
}

bool sc_sim_step(scSim *s, scError *err) {
  world_step(s);
  clear_external_torques(s);
  s->time += s->opt.dt;
  s->steps++;
  // Mean acceleration over the last n steps: the slot of the step n ago
  // is read, then takes this step's velocity.
  int n = s->opt.accel_steps;
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b]) continue;
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    double *old = s->vel_prev[(size_t)b * n + (size_t)(s->steps % n)];
    for (int i = 0; i < 3; ++i) {
      s->acc[b][i] = (v[i] - old[i]) / (n * s->opt.dt);
      old[i] = v[i];
    }
  }
  scs_vehicle_update(s);
  return check_state(s, err);
}

// The largest linear [m/s] or angular [rad/s] speed of a moving body, and
// that body (for the message when the model does not settle).
static double max_body_speed(const scSim *s, int *which) {
  double worst = 0.0;
  *which = -1;
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    const dReal *w = dBodyGetAngularVel(s->body[b]);
    double sp = fmax(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
                     sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
    if (!(sp <= worst)) worst = sp, *which = b; // NaN propagates
  }
  return worst;
}

bool sc_sim_settle(scSim *s, scError *err) {
  // Dynamic relaxation: the model runs with ODE's velocity damping (time
  // constant 10 ms) until every body is still for 0.1 s of simulated time.
  double scale = fmin(0.5, s->opt.dt / 0.01);
  dWorldSetDamping(s->world, scale, scale);
  // Drives hold their positions while the model settles.
  for (int i = 0; i < s->model->ndrive; ++i) s->drive[i].rate = 0.0;
  long max_steps = (long)ceil(s->opt.settle_max_s / s->opt.dt);
  long still_needed = (long)ceil(0.1 / s->opt.dt), still = 0;
  bool settled = false;
  double speed = 0.0;
  int fastest = -1;
  scs_gears_settle(s, true);
  scs_engines_hold(s, true);
  for (long i = 0; i < max_steps; ++i) {
    world_step(s);
    speed = max_body_speed(s, &fastest);
    if (!isfinite(speed)) break;
    still = speed < s->opt.settle_speed ? still + 1 : 0;
    if (still >= still_needed) {
      settled = true;
      break;
    }
  }
  dWorldSetDamping(s->world, 0.0, 0.0);
  clear_external_torques(s);
  scs_gears_settle(s, false);
  scs_engines_hold(s, false);
  if (!settled) {
    const char *who = fastest >= 0
        ? s->model->link[s->model->body[fastest].root_link].name : "?";
    sc_error_set(err, "static equilibrium not found within %g s (link '%s' "
                      "still moves at %.3g m/s or rad/s): the model may have "
                      "a free mechanism or no support", s->opt.settle_max_s,
                 who, speed);
    return false;
  }
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    dBodySetLinearVel(s->body[b], 0, 0, 0);
    dBodySetAngularVel(s->body[b], 0, 0, 0);
    memset(s->vel_prev[(size_t)b * s->opt.accel_steps], 0,
           sizeof *s->vel_prev * (size_t)s->opt.accel_steps);
    memset(s->acc[b], 0, sizeof s->acc[b]);
  }
  for (int i = 0; i < s->model->nsid; ++i) sc_axis_sid_settle(&s->axis_sid[i]);
  for (int i = 0; i < s->model->nbushing; ++i) {
    sc_ode_bushing_settle(&s->bushing[i]);
    // Record the static channel values (a zero-length look at the state).
    double x[6], v[6];
    sc_ode_bushing_deflection(&s->bushing[i], x, v);
    for (int c = 0; c < 6; ++c) {
      scChannel *ch = &s->bushing[i].channel[c];
      ch->x = x[c];
      ch->v = 0.0;
      ch->spring = sc_curve_force(&s->bushing[i].def.channel[c]->curve, x[c]);
      ch->damping = 0.0;
      ch->total = ch->spring;
    }
  }
  scs_clutches_refresh(s);
  scs_shafts_settle(s);
  scs_brakes_refresh(s);
  scs_vehicle_update(s);
  s->time = 0.0;
  s->steps = 0;
  return true;
}

bool scs_add_probes(scSim *s, const char *element, const char *const what[],
                    const double *const src[], int n, scError *err) {
  for (int k = 0; k < n; ++k) {
    char name[128];
    snprintf(name, sizeof name, "%.80s.%s", element, what[k]);
    if (!scs_add_probe(s, name, src[k])) {
      sc_error_set(err, "out of memory");
      return false;
    }
  }
  return true;
}

bool scs_add_probe(scSim *s, const char *name, const double *src) {
  if (s->nprobe == s->probe_cap) {
    int nc = s->probe_cap ? 2 * s->probe_cap : 16;
    Probe *p = realloc(s->probe, (size_t)nc * sizeof *p);
    if (!p) return false;
    s->probe = p;
    s->probe_cap = nc;
  }
  Probe *p = &s->probe[s->nprobe++];
  snprintf(p->name, sizeof p->name, "%s", name);
  p->src = src;
  return true;
}

int sc_sim_probe_count(const scSim *s) { return s->nprobe; }
const char *sc_sim_probe_name(const scSim *s, int i) {
  return (i >= 0 && i < s->nprobe) ? s->probe[i].name : NULL;
}
const double *sc_sim_probe_source(const scSim *s, int i) {
  return (i >= 0 && i < s->nprobe) ? s->probe[i].src : NULL;
}

double sc_sim_time(const scSim *s) { return s->time; }
int sc_sim_contact_count(const scSim *s) { return s->ncontact_last; }
long sc_sim_steps(const scSim *s) { return s->steps; }
const scModel *sc_sim_model(const scSim *s) { return s->model; }
const scForceRegistry *sc_sim_forces(const scSim *s) { return s->forces; }

const scOdeBushing *sc_sim_bushing(const scSim *s, int i) {
  return (i >= 0 && i < s->model->nbushing) ? &s->bushing[i] : NULL;
}

const scAxisSid *sc_sim_axis_sid(const scSim *s, int i) {
  return (i >= 0 && i < s->model->nsid) ? &s->axis_sid[i] : NULL;
}

scPose sc_sim_link_pose(const scSim *s, int link) {
  return scs_link_world(s, link);
}

void sc_sim_link_poses(const scSim *s, scPose *out) {
  for (int l = 0; l < s->model->nlink; ++l) out[l] = scs_link_world(s, l);
}

void sc_sim_body_motion(const scSim *s, int b, double pos[3], double vel[3],
                        double acc[3]) {
  for (int i = 0; i < 3; ++i) {
    double p = 0.0, v = 0.0;
    if (s->body[b]) {
      p = dBodyGetPosition(s->body[b])[i];
      v = dBodyGetLinearVel(s->body[b])[i];
    } else {
      p = body_zero_pose(s, b).p[i];
    }
    if (pos) pos[i] = p;
    if (vel) vel[i] = v;
    if (acc) acc[i] = s->acc[b][i];
  }
}

double sc_sim_body_energy(const scSim *s) {
  double e = 0.0;
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id || dBodyIsKinematic(id)) continue;
    dMass mass;
    dBodyGetMass(id, &mass);
    const dReal *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
    const dReal *p = dBodyGetPosition(id), *R = dBodyGetRotation(id);
    // angular velocity in body axes: R^T w (ODE's R is row-major 3x4)
    double wb[3];
    for (int i = 0; i < 3; ++i)
      wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
    double iw[3];
    for (int i = 0; i < 3; ++i)
      iw[i] = mass.I[i * 4 + 0] * wb[0] + mass.I[i * 4 + 1] * wb[1] +
              mass.I[i * 4 + 2] * wb[2];
    e += 0.5 * mass.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    e += 0.5 * (wb[0] * iw[0] + wb[1] * iw[1] + wb[2] * iw[2]);
    e -= mass.mass * (s->opt.gravity[0] * p[0] + s->opt.gravity[1] * p[1] +
                      s->opt.gravity[2] * p[2]);
  }
  return e;
}

void sc_sim_link_angular_velocity(const scSim *s, int link, double w[3]) {
  dBodyID id = scs_link_body(s, link);
  const dReal *aw = id ? dBodyGetAngularVel(id) : NULL;
  for (int i = 0; i < 3; ++i) w[i] = aw ? aw[i] : 0.0;
}

void sc_sim_angular_momentum(const scSim *s, const double about[3],
                             double L[3]) {
  L[0] = L[1] = L[2] = 0.0;
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id) continue;
    dMass mass;
    dBodyGetMass(id, &mass);
    const dReal *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
    const dReal *p = dBodyGetPosition(id), *R = dBodyGetRotation(id);
    double wb[3], iw[3], r[3]; // R I R^T w, with I in body axes
    for (int i = 0; i < 3; ++i)
      wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
    for (int i = 0; i < 3; ++i)
      iw[i] = mass.I[i * 4 + 0] * wb[0] + mass.I[i * 4 + 1] * wb[1] +
              mass.I[i * 4 + 2] * wb[2];
    for (int i = 0; i < 3; ++i) {
      L[i] += R[i * 4 + 0] * iw[0] + R[i * 4 + 1] * iw[1] + R[i * 4 + 2] * iw[2];
      r[i] = p[i] - about[i];
    }
    L[0] += mass.mass * (r[1] * v[2] - r[2] * v[1]);
    L[1] += mass.mass * (r[2] * v[0] - r[0] * v[2]);
    L[2] += mass.mass * (r[0] * v[1] - r[1] * v[0]);
  }
}
