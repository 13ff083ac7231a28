// The model's tree in ODE: a body per model body (at its centre of mass),
// a hinge or slider per moving joint (a driven joint's child is kinematic
// instead: the drive kind places it), and the loop joints that close
// mechanisms.
#include <math.h>
#include <stdio.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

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
    scPose p = scs_body_zero_pose(s, b);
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

static bool build_joints(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *jt = &m->joint[j];
    if (jt->type == SC_JOINT_FIXED || jt->type == SC_JOINT_FLOATING) continue;
    int d = drive_of_joint(m, j);
    dBodyID child = sc_sim_link_body(s, jt->child);
    dBodyID parent = sc_sim_link_body(s, jt->parent);
    if (d >= 0) {
      if (!child) {
        sc_error_set(err, "%s:%d: drive on joint '%s': its child is fixed",
                     m->path, m->drive[d].line, jt->name);
        return false;
      }
      dBodySetKinematic(child);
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
  }
  return true;
}

static bool build_loops(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->nloop; ++i) {
    const scLoopJoint *lp = &m->loop[i];
    dBodyID b1 = sc_sim_link_body(s, lp->link1);
    dBodyID b2 = sc_sim_link_body(s, lp->link2);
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

bool scs_build_structure(scSim *s, scError *err) {
  return build_bodies(s, err) && build_joints(s, err) && build_loops(s, err);
}
