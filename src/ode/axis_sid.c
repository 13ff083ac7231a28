// SID on one joint axis: torsion on a hinge, axial force on a slider.
#include <math.h>
#include <string.h>

#include "sidcar/axis_sid.h"

#include "damping_cap.h"

// (-pi, pi]
static double wrap_pi(double a) {
  if (a > M_PI || a <= -M_PI) {
    a = remainder(a, 2.0 * M_PI); // [-pi, pi]
    if (a <= -M_PI) a += 2.0 * M_PI;
  }
  return a;
}

static double read_raw(const scOdeAxisSid *e) {
  if (e->slider) {
    double x, v;
    sc_slider_frame_read(&e->slider_frame, &x, &v);
    return x;
  }
  return (double)dJointGetHingeAngle(e->joint);
}

// Reads the joint: continuous position (updating the unwrap) and rate.
static void read_axis(scOdeAxisSid *e, double *x, double *v) {
  double raw = read_raw(e);
  if (e->slider) {
    // dJointGetSliderPositionRate leaves out the rotation terms.
    sc_slider_frame_read(&e->slider_frame, &e->position, v);
  } else {
    e->position += wrap_pi(raw - e->raw_last);
    *v = (double)dJointGetHingeAngleRate(e->joint);
  }
  e->raw_last = raw;
  *x = e->position - e->offset;
}

bool sc_ode_axis_sid_init(scOdeAxisSid *e, dJointID joint, const scSidParams *p,
                      double offset, scError *err) {
  if (!joint) {
    sc_error_set(err, "axis sid: joint is 0");
    return false;
  }
  dJointType type = dJointGetType(joint);
  if (type != dJointTypeHinge && type != dJointTypeSlider) {
    sc_error_set(err,
                 "axis sid: joint must be a hinge or a slider (ODE "
                 "joint type %d)",
                 (int)type);
    return false;
  }
  if (!p) {
    sc_error_set(err, "axis sid: params are NULL");
    return false;
  }
  if (!sc_sid_validate(p, err)) {
    sc_error_prefix(err, type == dJointTypeHinge ? "axis sid (hinge)"
                                                 : "axis sid (slider)");
    return false;
  }
  if (!isfinite(offset)) {
    sc_error_set(err, "axis sid: offset must be finite (got %g)", offset);
    return false;
  }
  memset(e, 0, sizeof *e);
  e->joint = joint;
  e->slider = type == dJointTypeSlider;
  e->offset = offset;
  e->params = p;
  if (e->slider) sc_slider_frame_init(&e->slider_frame, joint);
  e->raw_last = read_raw(e);
  e->position = e->raw_last;
  e->state = sc_sid_state_start(p, e->position - offset);
  // The joint's forces: a hinge adds pure torques, a slider forces at the
  // centres of mass (its torques keep the joint, not the coordinate).
  dBodyID b0 = dJointGetBody(joint, 0), b1 = dJointGetBody(joint, 1);
  dVector3 ax;
  if (e->slider) dJointGetSliderAxis(joint, ax);
  else dJointGetHingeAxis(joint, ax);
  double a[3] = {ax[0], ax[1], ax[2]};
  for (int i = 0; i < 2; ++i) {
    dBodyID b = i ? b1 : b0;
    if (!b) continue;
    const dReal *c = dBodyGetPosition(b);
    double p0[3] = {c[0], c[1], c[2]};
    e->mobility += e->slider ? sc_ode_point_mobility(b, p0, a)
                             : sc_ode_turn_mobility(b, a);
  }
  return true;
}

void sc_ode_axis_sid_apply(scOdeAxisSid *e, double dt) {
  double x, v;
  read_axis(e, &x, &v);
  scSidForce f = sc_ode_sid_force(e->params, &e->state, x, v, e->mobility,
                                  dt, e->relaxing);
  e->channel = (scChannel){x, v, f.spring, f.damping, f.total, e->state.y};
  if (e->slider)
    dJointAddSliderForce(e->joint, (dReal)-f.total);
  else
    dJointAddHingeTorque(e->joint, (dReal)-f.total);
}

void sc_ode_axis_sid_settle(scOdeAxisSid *e) {
  double x, v;
  read_axis(e, &x, &v);
  e->state = sc_sid_state_settled(e->params, x);
}
