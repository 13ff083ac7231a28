// The 6-DOF SID bushing: three translations and the rotation vector of
// frame 2 relative to frame 1, one SID channel each; forces equal and
// opposite on the two bodies at frame 2's origin. Derivations in
// docs/ode-elements.md and in ode_sid.h.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "damping_cap.h"
#include "rotation.h"
#include "sidcar/bushing.h"

static const char *const kChannelNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
// A frame quaternion must be unit within this (then it is normalised).
static const double kUnitTolerance = 1e-6;

// The kinematics of one bushing at the current ODE state.
typedef struct Kinematics {
  double x[6], v[6];   // deflections and rates
  double pB[3];        // frame 2's origin in the world [m]
  double RA[9], RB[9]; // frame axes in the world
  double jr_coef;      // the [theta]x^2 coefficient of J_r^{-1}(theta)
} Kinematics;

// A body's pose and velocity, world frame. body = 0: the world at rest.
typedef struct BodyState {
  double pos[3], quat[4], R[9], lvel[3], avel[3];
} BodyState;

static void read_body(dBodyID body, BodyState *s) {
  if (!body) {
    memset(s, 0, sizeof *s);
    s->quat[0] = 1.0;
    s->R[0] = s->R[4] = s->R[8] = 1.0;
    return;
  }
  const dReal *p = dBodyGetPosition(body);
  const dReal *q = dBodyGetQuaternion(body);
  const dReal *R = dBodyGetRotation(body); // 3x4, row-major
  const dReal *lv = dBodyGetLinearVel(body);
  const dReal *av = dBodyGetAngularVel(body);
  for (int i = 0; i < 3; ++i) {
    s->pos[i] = (double)p[i];
    s->lvel[i] = (double)lv[i];
    s->avel[i] = (double)av[i];
    for (int j = 0; j < 3; ++j) s->R[3 * i + j] = (double)R[4 * i + j];
  }
  for (int i = 0; i < 4; ++i) s->quat[i] = (double)q[i];
}

// A frame (pos, quat in the body) in the world: origin p, quaternion q.
static void frame_world(const BodyState *s, const double pos[3],
                        const double quat[4], double p[3], double q[4]) {
  double rp[3];
  sc_rot_mul_v(s->R, pos, rp);
  for (int i = 0; i < 3; ++i) p[i] = s->pos[i] + rp[i];
  sc_quat_mul(s->quat, quat, q);
}

// Velocity of the point p moving with the body.
static void point_velocity(const BodyState *s, const double p[3],
                           double out[3]) {
  double r[3] = {p[0] - s->pos[0], p[1] - s->pos[1], p[2] - s->pos[2]};
  double wr[3];
  sc_vec3_cross(s->avel, r, wr);
  for (int i = 0; i < 3; ++i) out[i] = s->lvel[i] + wr[i];
}

static void kinematics(const scBushingDef *d, Kinematics *k) {
  BodyState s1, s2;
  read_body(d->body1, &s1);
  read_body(d->body2, &s2);
  double pA[3], qA[4], qB[4];
  frame_world(&s1, d->pos1, d->quat1, pA, qA);
  frame_world(&s2, d->pos2, d->quat2, k->pB, qB);
  sc_quat_to_matrix(qA, k->RA);
  sc_quat_to_matrix(qB, k->RB);

  // Translation: d = R_A^T (p_B - p_A), d' = R_A^T (v_B(p_B) - v_A(p_B)).
  double r[3], vA[3], vB[3], dv[3];
  for (int i = 0; i < 3; ++i) r[i] = k->pB[i] - pA[i];
  point_velocity(&s1, k->pB, vA);
  point_velocity(&s2, k->pB, vB);
  for (int i = 0; i < 3; ++i) dv[i] = vB[i] - vA[i];
  sc_rot_tmul_v(k->RA, r, k->x);
  sc_rot_tmul_v(k->RA, dv, k->v);

  // Rotation: theta = log(q_A^* q_B), theta' = J_r^{-1} R_B^T (w_B - w_A).
  double qAc[4], qrel[4], dw[3], wrel[3];
  sc_quat_conj(qA, qAc);
  sc_quat_mul(qAc, qB, qrel);
  sc_rot_log_quat(qrel, k->x + 3, &k->jr_coef);
  for (int i = 0; i < 3; ++i) dw[i] = s2.avel[i] - s1.avel[i];
  sc_rot_tmul_v(k->RB, dw, wrel);
  sc_rot_jr_inv(k->x + 3, k->jr_coef, wrel, k->v + 3);
}

static bool check_finite3(const double v[3], const char *what, scError *err) {
  for (int i = 0; i < 3; ++i) {
    if (!isfinite(v[i])) {
      sc_error_set(err, "bushing: %s[%d] is not finite (%g)", what, i, v[i]);
      return false;
    }
  }
  return true;
}

static bool normalise_quat(double q[4], const char *what, scError *err) {
  for (int i = 0; i < 4; ++i) {
    if (!isfinite(q[i])) {
      sc_error_set(err, "bushing: %s[%d] is not finite (%g)", what, i, q[i]);
      return false;
    }
  }
  double n = sc_quat_norm(q);
  if (!(fabs(n - 1.0) <= kUnitTolerance)) {
    sc_error_set(err,
                 "bushing: %s must be a unit quaternion w,x,y,z "
                 "(|q| = %.9g)",
                 what, n);
    return false;
  }
  for (int i = 0; i < 4; ++i) q[i] /= n;
  return true;
}

void sc_ode_bushing_frame2_from_frame1(scBushingDef *def) {
  BodyState s1, s2;
  read_body(def->body1, &s1);
  read_body(def->body2, &s2);
  double pA[3], qA[4];
  frame_world(&s1, def->pos1, def->quat1, pA, qA);
  // pos2 = R_2^T (p_A - x_2), quat2 = q_2^* q_A
  double r[3], q2c[4];
  for (int i = 0; i < 3; ++i) r[i] = pA[i] - s2.pos[i];
  sc_rot_tmul_v(s2.R, r, def->pos2);
  sc_quat_conj(s2.quat, q2c);
  sc_quat_mul(q2c, qA, def->quat2);
  double n = sc_quat_norm(def->quat2);
  for (int i = 0; i < 4; ++i) def->quat2[i] /= n;
}

bool sc_ode_bushing_init(scOdeBushing *b, const scBushingDef *def,
                         scError *err) {
  if (!def->body2) {
    sc_error_set(err, "bushing: body2 must not be 0 (the world may only be "
                      "body1)");
    return false;
  }
  if (def->body1 == def->body2) {
    sc_error_set(err, "bushing: body1 and body2 are the same body");
    return false;
  }
  scBushingDef d = *def;
  if (!check_finite3(d.pos1, "pos1", err) ||
      !check_finite3(d.pos2, "pos2", err) ||
      !normalise_quat(d.quat1, "quat1", err) ||
      !normalise_quat(d.quat2, "quat2", err))
    return false;
  for (int c = 0; c < 6; ++c) {
    char prefix[32];
    snprintf(prefix, sizeof prefix, "bushing channel %s", kChannelNames[c]);
    if (!d.channel[c]) {
      sc_error_set(err, "%s: params are NULL", prefix);
      return false;
    }
    if (!sc_sid_validate(d.channel[c], err)) {
      sc_error_prefix(err, prefix);
      return false;
    }
  }
  memset(b, 0, sizeof *b);
  b->def = d;
  for (int c = 0; c < 6; ++c) b->state[c] = sc_sid_state_zero();
  // Channel c's force acts at p_B along frame 1's axis c on both bodies;
  // its torque about that axis is a pure torque.
  Kinematics k;
  kinematics(&b->def, &k);
  for (int c = 0; c < 3; ++c) {
    double ax[3] = {k.RA[0 * 3 + c], k.RA[1 * 3 + c], k.RA[2 * 3 + c]};
    b->mobility[c] = sc_ode_point_mobility(d.body1, k.pB, ax) +
                     sc_ode_point_mobility(d.body2, k.pB, ax);
    b->mobility[c + 3] = sc_ode_turn_mobility(d.body1, ax) +
                         sc_ode_turn_mobility(d.body2, ax);
  }
  return true;
}

void sc_ode_bushing_deflection(const scOdeBushing *b, double x[6],
                               double v[6]) {
  Kinematics k;
  kinematics(&b->def, &k);
  for (int c = 0; c < 6; ++c) {
    x[c] = k.x[c];
    v[c] = k.v[c];
  }
}

void sc_ode_bushing_apply(scOdeBushing *b, double dt) {
  Kinematics k;
  kinematics(&b->def, &k);
  double gen[6]; // F (frame 1 axes) and M (generalised, on theta)
  for (int c = 0; c < 6; ++c) {
    scSidForce f = sc_ode_sid_force(b->def.channel[c], &b->state[c], k.x[c],
                                    k.v[c], b->mobility[c], dt, b->relaxing);
    b->channel[c] = (scChannel){k.x[c], k.v[c], f.spring, f.damping,
                                f.total, b->state[c].y};
    gen[c] = f.total;
  }
  // f = R_A F on body1, -f on body2, both at p_B; tau = R_B J_r^{-T} M on
  // body1, -tau on body2.
  double fw[3], tb[3], tw[3];
  sc_rot_mul_v(k.RA, gen, fw);
  sc_rot_jr_inv_transpose(k.x + 3, k.jr_coef, gen + 3, tb);
  sc_rot_mul_v(k.RB, tb, tw);
  for (int i = 0; i < 3; ++i) {
    b->force_world[i] = -fw[i];
    b->torque_world[i] = -tw[i];
    b->point_world[i] = k.pB[i];
  }
  if (b->def.body1) {
    dBodyAddForceAtPos(b->def.body1, (dReal)fw[0], (dReal)fw[1], (dReal)fw[2],
                       (dReal)k.pB[0], (dReal)k.pB[1], (dReal)k.pB[2]);
    dBodyAddTorque(b->def.body1, (dReal)tw[0], (dReal)tw[1], (dReal)tw[2]);
  }
  dBodyAddForceAtPos(b->def.body2, (dReal)-fw[0], (dReal)-fw[1], (dReal)-fw[2],
                     (dReal)k.pB[0], (dReal)k.pB[1], (dReal)k.pB[2]);
  dBodyAddTorque(b->def.body2, (dReal)-tw[0], (dReal)-tw[1], (dReal)-tw[2]);
}

void sc_ode_bushing_settle(scOdeBushing *b) {
  Kinematics k;
  kinematics(&b->def, &k);
  for (int c = 0; c < 6; ++c)
    b->state[c] = sc_sid_state_settled(b->def.channel[c], k.x[c]);
}
