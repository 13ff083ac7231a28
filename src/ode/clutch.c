// The friction clutch on ODE (sidcar/clutch.h): an angular motor with
// target relative rate 0 and the torque capacity as its force limit does
// stick and slip in one constraint. docs/clutch.md.
#include "sidcar/clutch.h"

#include <math.h>
#include <string.h>

static double dot3(const double *a, const dReal *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

bool sc_ode_clutch_init(scOdeClutch *c, dWorldID world, dBodyID b1,
                        dBodyID b2, const double axis[3], double lock_speed,
                        const char **why) {
  memset(c, 0, sizeof *c);
  double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!b2 || b1 == b2) {
    if (why) *why = "the clutch needs two different bodies (body 2 moving)";
    return false;
  }
  if (!(n > 1e-12)) {
    if (why) *why = "the clutch axis is zero";
    return false;
  }
  double a[3] = {axis[0] / n, axis[1] / n, axis[2] / n};
  c->body1 = b1;
  c->body2 = b2;
  c->lock_speed = lock_speed;
  dVector3 ab = {a[0], a[1], a[2], 0};
  if (b1) dBodyVectorFromWorld(b1, a[0], a[1], a[2], ab);
  for (int i = 0; i < 3; ++i) c->axis_body1[i] = ab[i];
  c->motor = dJointCreateAMotor(world, 0);
  // Body 2 alone (a brake on the ground) is node 0 with a world axis: no
  // reversed attachment to think about.
  if (b1)
    dJointAttach(c->motor, b1, b2);
  else
    dJointAttach(c->motor, b2, 0);
  dJointSetAMotorMode(c->motor, dAMotorUser);
  dJointSetAMotorNumAxes(c->motor, 1);
  dJointSetAMotorAxis(c->motor, 0, b1 ? 1 : 0, a[0], a[1], a[2]);
  dJointSetAMotorParam(c->motor, dParamVel, 0.0);
  dJointSetAMotorParam(c->motor, dParamFMax, 0.0);
  dJointSetFeedback(c->motor, &c->fb);
  dJointDisable(c->motor); // capacity 0: no constraint row
  double w1, w2;
  sc_ode_clutch_rates(c, &w1, &w2);
  c->state.w1 = w1;
  c->state.w2 = w2;
  c->state.slip = w1 - w2;
  c->state.locked = fabs(c->state.slip) <= lock_speed ? 1.0 : 0.0;
  return true;
}

// The axis in the world now (it turns with body 1).
static void world_axis(const scOdeClutch *c, double aw[3]) {
  dVector3 a = {c->axis_body1[0], c->axis_body1[1], c->axis_body1[2], 0};
  if (c->body1)
    dBodyVectorToWorld(c->body1, c->axis_body1[0], c->axis_body1[1],
                       c->axis_body1[2], a);
  for (int i = 0; i < 3; ++i) aw[i] = a[i];
}

void sc_ode_clutch_rates(const scOdeClutch *c, double *w1, double *w2) {
  double aw[3];
  world_axis(c, aw);
  *w1 = c->body1 ? dot3(aw, dBodyGetAngularVel(c->body1)) : 0.0;
  *w2 = dot3(aw, dBodyGetAngularVel(c->body2));
}

void sc_ode_clutch_before_step(scOdeClutch *c, double capacity) {
  if (!(capacity > 0.0)) capacity = 0.0;
  c->state.capacity = capacity;
  dJointSetAMotorParam(c->motor, dParamFMax, capacity);
  // Released: the disabled motor adds no row and costs the step nothing.
  if (capacity > 0.0)
    dJointEnable(c->motor);
  else
    dJointDisable(c->motor);
  double w1, w2;
  sc_ode_clutch_rates(c, &w1, &w2);
  c->slip_begin = w1 - w2;
  memset(&c->fb, 0, sizeof c->fb);
}

void sc_ode_clutch_after_step(scOdeClutch *c, double dt) {
  scClutchState *st = &c->state;
  sc_ode_clutch_rates(c, &st->w1, &st->w2);
  st->slip = st->w1 - st->w2;
  double aw[3];
  world_axis(c, aw);
  // body 2 is node 1, or node 0 when it is alone on the motor
  st->torque = dot3(aw, c->body1 ? c->fb.t2 : c->fb.t1);
  st->dissipated += st->torque * 0.5 * (c->slip_begin + st->slip) * dt;
  st->locked = fabs(st->slip) <= c->lock_speed ? 1.0 : 0.0;
}

void sc_ode_clutch_destroy(scOdeClutch *c) {
  if (c->motor) dJointDestroy(c->motor);
  c->motor = 0;
}
