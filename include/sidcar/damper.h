/// @file damper.h
/// A shock absorber on a slider or hinge axis, usable from any ODE program:
/// force -F(rate) along the joint axis between its two bodies (equal and
/// opposite), F a monotone non-decreasing force-velocity curve through 0:0
/// (an scCurve: linear F = c v, or a table, monotone cubic between points
/// and linear beyond). Slider: m/s and N, the exact rate of scSliderFrame;
/// hinge: rad/s and N m, dJointGetHingeAngleRate. Explicit: the force comes
/// from the rate at the start of the step, stable while c dt / m_eff < 2
/// (docs/ode-elements.md).
#ifndef SIDCAR_DAMPER_H
#define SIDCAR_DAMPER_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/curve.h"
#include "sidcar/error.h"
#include "sidcar/force_registry.h"
#include "sidcar/slider_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scOdeDamper {
  dJointID joint;             ///< a hinge or a slider
  bool slider;                ///< set by init
  const scCurve *curve;       ///< F(rate): not owned, must outlive it
  scSliderFrame slider_frame; ///< slider only: the exact rate
  size_t hint;                ///< table search hint
  double rate;                ///< joint rate of the last apply [m/s, rad/s]
  double force;               ///< F(rate) of the last apply [N, N m]; the
                              ///< joint got -force along its axis
} scOdeDamper;

/// Checks that a curve is a damper curve: linear with c >= 0 and no stops,
/// or a table with F non-decreasing and F(0) = 0. Message names the fault.
bool sc_damper_curve_check(const scCurve *curve, scError *err);

/// Steepest slope dF/drate of the curve [N s/m or N m s/rad] (the cubic's
/// largest tangent, which can exceed the points' secants).
double sc_damper_curve_max_slope(const scCurve *curve);

/// Attaches the damper to a hinge or slider joint. Fails, with a message
/// starting "damper: ", for a joint that is 0 or of another type, a NULL
/// curve or one sc_damper_curve_check rejects.
bool sc_ode_damper_init(scOdeDamper *d, dJointID joint, const scCurve *curve,
                        scError *err);

/// Reads the rate and adds -F(rate) along the axis (call before the step).
void sc_ode_damper_apply(scOdeDamper *d, double dt);

/// The mass [kg] (slider) or moment of inertia about the hinge line
/// [kg m^2] the damper acts on, from the joint's two bodies alone: the
/// reduced value m1 m2 / (m1 + m2), or the one body's against the world.
/// A body that carries others through joints has more in truth, so the
/// estimate is low and the limit below conservative.
double sc_ode_damper_mass(const scOdeDamper *d);
/// The same for any hinge or slider (an axis SID's stability bound).
double sc_ode_joint_axis_mass(dJointID joint, bool slider);

/// The largest stable step [s]: 2 m_eff / max slope (infinity for c = 0).
double sc_ode_damper_dt_limit(const scOdeDamper *d);

/// Registers it (no channels: a recorder reads rate and force directly).
int sc_force_registry_add_damper(scForceRegistry *r, const char *name,
                                 scOdeDamper *d);

#ifdef __cplusplus
}
#endif

#endif
