// The model's tree in ODE: a body per model body (at its centre of mass),
// a hinge or slider per moving joint (a driven joint's child is kinematic
// instead: the drive kind places it), and the loop joints that close
// mechanisms.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

static int drive_of_joint(const scModel *m, int j) {
  for (int i = 0; i < m->ndrive; ++i)
    if (m->drive[i].joint == j) return i;
  return -1;
}

// The block of a reduced engine whose pistons and con-rods it carries:
// their masses and inertias merged into its own at the zero configuration
// (crank angle 0), ODE's way: each part turned into the block's axes and
// moved to where it is, then added. *com_shift [m] is where the merged
// centre of mass lies from the block's own, in its root link's axes.
static void merge_reduced(const scSim *s, int b, dMass *mass,
                          double com_shift[3]) {
  const scModel *m = s->model;
  scPose block_com = sc_pose_identity();
  for (int i = 0; i < 3; ++i) block_com.p[i] = m->body[b].com[i];
  scPose block0 = sc_pose_mul(&s->link_zero[m->body[b].root_link],
                              &block_com);
  scPose block0_inv = sc_pose_inverse(&block0);
  for (int pb = 0; pb < m->nbody; ++pb) {
    if (!m->body[pb].reduced && !m->body[pb].rotor) continue;
    // a reduced part belongs to the block its engine's crank turns in, a
    // reduced rotor to its sidcar:rotors' housing
    bool mine = false;
    for (int r = 0; r < m->nrotors; ++r)
      for (int k = 0; m->rotors[r].reduced && m->rotors[r].housing == b &&
                      k < m->rotors[r].njoint; ++k)
        mine = mine || m->link[m->joint[m->rotors[r].joint[k]].child].body == pb;
    for (int e = 0; e < m->nengine; ++e) {
      const scEngineDef *d = &m->engine[e];
      if (!d->reduced || m->link[m->joint[d->crank].parent].body != b)
        continue;
      for (int c = 0; c < d->npiston; ++c)
        mine = mine || m->link[m->joint[d->piston[c]].child].body == pb ||
               m->link[m->joint[d->rod_joint[c]].child].body == pb;
    }
    if (!mine) continue;
    scPose pose = scs_body_zero_pose(s, pb);
    scPose rel = sc_pose_mul(&block0_inv, &pose);
    const double *I = m->body[pb].inertia;
    dMass pm;
    dMassSetParameters(&pm, m->body[pb].mass, 0, 0, 0, I[0], I[3], I[5],
                       I[1], I[2], I[4]);
    double R9[9];
    sc_quat_to_matrix(rel.q, R9);
    dMatrix3 R = {R9[0], R9[1], R9[2], 0, R9[3], R9[4], R9[5], 0,
                  R9[6], R9[7], R9[8], 0};
    dMassRotate(&pm, R);
    dMassTranslate(&pm, rel.p[0], rel.p[1], rel.p[2]);
    dMassAdd(mass, &pm);
  }
  for (int i = 0; i < 3; ++i) com_shift[i] = mass->c[i];
  dMassTranslate(mass, -mass->c[0], -mass->c[1], -mass->c[2]);
}

// True when body b is the block of a reduced engine or the housing of
// reduced rotors.
static bool carries_reduced(const scModel *m, int b) {
  for (int r = 0; r < m->nrotors; ++r)
    if (m->rotors[r].reduced && m->rotors[r].housing == b) return true;
  for (int e = 0; e < m->nengine; ++e)
    if (m->engine[e].reduced &&
        m->link[m->joint[m->engine[e].crank].parent].body == b)
      return true;
  return false;
}

static bool build_bodies(scSim *s, scError *err) {
  const scModel *m = s->model;
  double (*com)[3] = calloc((size_t)m->nbody, sizeof *com);
  if (!com) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int b = 0; b < m->nbody; ++b)
    for (int i = 0; i < 3; ++i) com[b][i] = m->body[b].com[i];
  for (int b = 0; b < m->nbody; ++b) {
    const scBody *body = &m->body[b];
    if (body->is_world) continue;
    const char *name = m->link[body->root_link].name;
    if (!(body->mass > 0.0)) {
      sc_error_set(err, "%s: body '%s' has no mass: it cannot be simulated",
                   m->path, name);
      free(com);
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
      free(com);
      return false;
    }
    scPose p = scs_body_zero_pose(s, b);
    if (carries_reduced(m, b)) {
      double shift[3];
      merge_reduced(s, b, &mass, shift);
      scPose sh = sc_pose_identity();
      for (int i = 0; i < 3; ++i) {
        sh.p[i] = shift[i];
        com[b][i] += shift[i];
        s->com_shift[b][i] = shift[i];
      }
      p = sc_pose_mul(&p, &sh);
    }
    s->body[b] = dBodyCreate(s->world);
    dBodySetMass(s->body[b], &mass);
    scs_pose_to_ode(&p, s->body[b]);
    // a reduced engine's part: placed by the engine, in no island; a
    // reduced rotor: placed by the rotors' kind (rotors.c)
    if (body->reduced || body->rotor) dBodySetKinematic(s->body[b]);
  }
  for (int l = 0; l < m->nlink; ++l) {
    scPose com_inv = sc_pose_identity();
    for (int i = 0; i < 3; ++i) com_inv.p[i] = -com[m->link[l].body][i];
    s->link_in_body[l] = sc_pose_mul(&com_inv, &m->link[l].in_body);
  }
  free(com);
  return true;
}

static bool build_joints(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *jt = &m->joint[j];
    if (jt->type == SC_JOINT_FIXED || jt->type == SC_JOINT_FLOATING) continue;
    // a reduced engine's piston or con-rod: the crank angle places it
    if (m->body[m->link[jt->child].body].reduced) continue;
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
    // a reduced rotor's hinge: no rows; its angle, rate and torques serve
    // the elements on it, the rotors' kind moves its bodies (rotors.c)
    if (m->body[m->link[jt->child].body].rotor) dJointDisable(id);
  }
  return true;
}

static bool build_loops(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->nloop; ++i) {
    const scLoopJoint *lp = &m->loop[i];
    if (sc_model_loop_reduced(m, i)) continue;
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
