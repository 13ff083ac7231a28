// The post-step position projection of sidcar:loop project="true".
//
// dWorldStep meets the joints at the velocity level and corrects their
// position error by ERP per step. A point on a body turning at w moves on
// an arc while the step moves the body's centre on a line: every step
// leaves a gap of about r (w dt)^2 / 2 in a joint at r from the centre,
// and the loop settles at that drift over ERP (a slider-crank at 3000 rpm
// and dt 1e-4 s: 1.2e-4 m at ERP 0.2, 3e-5 m at 0.8; docs/engine.md).
//
// The projection: after the step, one more dWorldStep of the bodies joined
// to a projected loop (its island, through enabled joints other than
// contacts) with their velocities zero, no gravity, no damping, motors
// held, contacts off and ERP 1. Its solve gives the smallest velocity, in
// the bodies' mass metric, that closes every joint of the island within a
// step; moving by it is one Gauss-Newton step of the mass-weighted
// projection onto the joints, which leaves a gap of second order in the
// one it closed (about gap^2 / r). Each body's velocity is then the
// step's plus that move over dt: the mean velocity of its motion over the
// step, as ERP's correction velocity makes it without the projection (the
// step's own velocity is tangent to the joints at the step's start, a
// step behind the positions). The joints' feedback, the world's settings
// and every other body are as before. No force element is called:
// forces, SID states and probes see only the result. The projection is a
// dWorldStep also when the run steps with QuickStep (an exact solve).
//
// Its move is the mass metric's smallest, so on a body with a coordinate
// the joints leave free it turns that coordinate too: a pendulum on a
// turning flywheel is turned about its centre by (m L / a) gap sin(phi)
// each step and its swing relaxes (docs/driveline.md). Meant for
// mechanisms the joints fix, like a slider-crank.
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"

typedef struct SavedJoint {
  dJointID j;
  bool contact;          // disabled for the projection
  bool motor;            // a hinge or slider motor: its target rate held 0
  double vel;            // the motor's target rate
  dJointFeedback *fb, fb_saved;
} SavedJoint;

struct scsProjection {
  dBodyID *seed;         // the bodies of the projected loops
  int nseed;
  dBodyID *island;       // this step's island (a body once)
  double (*vel)[6];      // their saved linear and angular velocities
  int nisland;
  bool *off;             // nbody: disabled for the projection
  SavedJoint *joint;
  int njoint, joint_cap;
};

static bool in_island(const scsProjection *p, dBodyID b) {
  for (int i = 0; i < p->nisland; ++i)
    if (p->island[i] == b) return true;
  return false;
}

static bool joint_saved(const scsProjection *p, dJointID j) {
  for (int i = 0; i < p->njoint; ++i)
    if (p->joint[i].j == j) return true;
  return false;
}

bool scs_projection_build(scSim *s, scError *err) {
  const scModel *m = s->model;
  int n = 0;
  for (int i = 0; i < m->nloop; ++i) n += m->loop[i].project ? 2 : 0;
  if (n == 0) return true;
  scsProjection *p = calloc(1, sizeof *p);
  if (p) {
    p->seed = calloc((size_t)n, sizeof *p->seed);
    p->island = calloc((size_t)m->nbody, sizeof *p->island);
    p->vel = calloc((size_t)m->nbody, sizeof *p->vel);
    p->off = calloc((size_t)m->nbody, sizeof *p->off);
  }
  s->projection = p;
  if (!p || !p->seed || !p->island || !p->vel || !p->off) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nloop; ++i) {
    if (!m->loop[i].project) continue;
    dBodyID b[2] = {sc_sim_link_body(s, m->loop[i].link1),
                    sc_sim_link_body(s, m->loop[i].link2)};
    // A loop on a kinematic body is no ODE joint (the reduced engine's
    // piston pins: the parts are placed from the crank angle).
    if ((b[0] && dBodyIsKinematic(b[0])) || (b[1] && dBodyIsKinematic(b[1])))
      continue;
    for (int k = 0; k < 2; ++k)
      if (b[k]) p->seed[p->nseed++] = b[k];
  }
  return true;
}

void scs_projection_free(scsProjection *p) {
  if (!p) return;
  free(p->seed);
  free(p->island);
  free(p->vel);
  free(p->off);
  free(p->joint);
  free(p);
}

// The island of the seeds through enabled joints other than contacts, and
// the joints on it; false when out of memory.
static bool find_island(scsProjection *p) {
  p->nisland = p->njoint = 0;
  for (int i = 0; i < p->nseed; ++i)
    if (!in_island(p, p->seed[i])) p->island[p->nisland++] = p->seed[i];
  for (int i = 0; i < p->nisland; ++i) { // grows while walked
    dBodyID b = p->island[i];
    for (int k = 0; k < dBodyGetNumJoints(b); ++k) {
      dJointID j = dBodyGetJoint(b, k);
      if (!dJointIsEnabled(j) || joint_saved(p, j)) continue;
      if (p->njoint == p->joint_cap) {
        int cap = p->joint_cap ? 2 * p->joint_cap : 64;
        SavedJoint *g = realloc(p->joint, (size_t)cap * sizeof *g);
        if (!g) return false;
        p->joint = g;
        p->joint_cap = cap;
      }
      SavedJoint *sj = &p->joint[p->njoint++];
      memset(sj, 0, sizeof *sj);
      sj->j = j;
      sj->contact = dJointGetType(j) == dJointTypeContact;
      if (sj->contact) continue;
      for (int e = 0; e < 2; ++e) {
        dBodyID o = dJointGetBody(j, e);
        if (o && !in_island(p, o)) p->island[p->nisland++] = o;
      }
    }
  }
  return true;
}

// Holds (begin) or restores the island's joints: contacts off, motors at
// rate 0, feedback kept.
static void hold_joints(scsProjection *p, bool begin) {
  for (int i = 0; i < p->njoint; ++i) {
    SavedJoint *sj = &p->joint[i];
    if (sj->contact) {
      if (begin) dJointDisable(sj->j);
      else dJointEnable(sj->j);
      continue;
    }
    int type = dJointGetType(sj->j);
    if (begin) {
      sj->fb = dJointGetFeedback(sj->j);
      if (sj->fb) sj->fb_saved = *sj->fb;
      sj->motor = type == dJointTypeHinge || type == dJointTypeSlider;
      if (type == dJointTypeHinge) {
        sj->vel = dJointGetHingeParam(sj->j, dParamVel);
        dJointSetHingeParam(sj->j, dParamVel, 0.0);
      } else if (type == dJointTypeSlider) {
        sj->vel = dJointGetSliderParam(sj->j, dParamVel);
        dJointSetSliderParam(sj->j, dParamVel, 0.0);
      }
    } else {
      if (sj->fb) *sj->fb = sj->fb_saved;
      if (type == dJointTypeHinge) dJointSetHingeParam(sj->j, dParamVel, sj->vel);
      else if (type == dJointTypeSlider)
        dJointSetSliderParam(sj->j, dParamVel, sj->vel);
    }
  }
}

bool scs_projection_step(scSim *s) {
  scsProjection *p = s->projection;
  if (!p) return true;
  if (!find_island(p)) return false;
  const scModel *m = s->model;
  for (int b = 0; b < m->nbody; ++b) { // only the island moves
    dBodyID id = s->body[b];
    p->off[b] = id && dBodyIsEnabled(id) && !in_island(p, id);
    if (p->off[b]) dBodyDisable(id);
  }
  for (int i = 0; i < p->nisland; ++i) {
    const dReal *v = dBodyGetLinearVel(p->island[i]);
    const dReal *w = dBodyGetAngularVel(p->island[i]);
    for (int k = 0; k < 3; ++k) {
      p->vel[i][k] = v[k];
      p->vel[i][3 + k] = w[k];
    }
    dBodySetLinearVel(p->island[i], 0, 0, 0);
    dBodySetAngularVel(p->island[i], 0, 0, 0);
  }
  hold_joints(p, true);
  dWorldID w = s->world;
  dVector3 g;
  dWorldGetGravity(w, g);
  double erp = dWorldGetERP(w), lin = dWorldGetLinearDamping(w),
         ang = dWorldGetAngularDamping(w);
  dWorldSetGravity(w, 0, 0, 0);
  dWorldSetERP(w, 1.0);
  dWorldSetDamping(w, 0.0, 0.0);
  dWorldStep(w, s->opt.dt);
  dWorldSetGravity(w, g[0], g[1], g[2]);
  dWorldSetERP(w, erp);
  dWorldSetDamping(w, lin, ang);
  hold_joints(p, false);
  for (int i = 0; i < p->nisland; ++i) { // the step's rates + the move's
    const double *v = p->vel[i];
    const dReal *dv = dBodyGetLinearVel(p->island[i]);
    const dReal *dw = dBodyGetAngularVel(p->island[i]);
    dBodySetLinearVel(p->island[i], v[0] + dv[0], v[1] + dv[1], v[2] + dv[2]);
    dBodySetAngularVel(p->island[i], v[3] + dw[0], v[4] + dw[1], v[5] + dw[2]);
  }
  for (int b = 0; b < m->nbody; ++b)
    if (p->off[b]) dBodyEnable(s->body[b]);
  return true;
}
