/// @file axis_sid.h
/// SID on a joint axis: hinge (torsion) or slider (axial force), on any
/// ODE program's dJointID. Call sc_ode_axis_sid_apply before every dWorldStep.
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations: docs/ode-elements.md. Included by sidcar/ode_sid.h.
#ifndef SIDCAR_AXIS_SID_H
#define SIDCAR_AXIS_SID_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/ode_channel.h"
#include "sidcar/sid.h"
#include "sidcar/slider_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scOdeAxisSid {
  dJointID joint;            ///< a hinge or a slider joint
  bool slider;               ///< true for a slider (set by init)
  double offset;             ///< joint position where x = 0 [rad or m]
  const scSidParams *params; ///< not owned: must outlive the element
  scSidState state;          ///< SID state of the channel
  scChannel channel;         ///< values of the last apply
  /// Hinge only: dJointGetHingeAngle wraps to (-pi, pi]; the element keeps
  /// a continuous angle by adding each read's change, itself wrapped to
  /// (-pi, pi], to the angle of the previous read. It follows any number of
  /// turns as long as the shaft turns less than half a turn between two
  /// reads (apply or settle). Slider: both are the slider position.
  double raw_last;           ///< joint position at the last read [rad or m]
  double position;           ///< continuous joint position [rad or m]
  scSliderFrame slider_frame; ///< slider only: position and exact rate
  bool relaxing;             ///< true: sc_sid_relax_step, no state (a
                             ///< search of the static equilibrium)
  double mobility;           ///< the damping cap's bound on the axis's
                             ///< mobility (src/ode/damping_cap.h), at init
} scOdeAxisSid;

/// Attaches SID to a hinge or slider. x = joint position - offset (for a
/// hinge the continuous angle, which starts at dJointGetHingeAngle at init,
/// in (-pi, pi]); v = dJointGetHingeAngleRate / dJointGetSliderPositionRate.
/// The element adds -f along the axis (dJointAddHingeTorque /
/// dJointAddSliderForce: +axis on the joint's first body, -axis on the
/// second). The state starts at zero (sc_sid_state_zero). Fails, with a
/// message starting "axis sid: ", for a joint that is 0 or not a hinge or
/// slider, or bad params (p = NULL, or sc_sid_validate fails).
bool sc_ode_axis_sid_init(scOdeAxisSid *e, dJointID joint, const scSidParams *p,
                      double offset, scError *err);

/// Reads the joint, steps SID over dt [s], adds the torque or force.
void sc_ode_axis_sid_apply(scOdeAxisSid *e, double dt);

/// Initialises the state as settled at the joint's current deflection.
void sc_ode_axis_sid_settle(scOdeAxisSid *e);

#ifdef __cplusplus
}
#endif

#endif
