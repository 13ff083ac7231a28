/// @file slider_frame.h
/// A slider joint's position and its exact rate (scSliderFrame), for the
/// elements on a slider axis (SID, damper).
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations: docs/ode-elements.md. Included by sidcar/ode_sid.h.
#ifndef SIDCAR_SLIDER_FRAME_H
#define SIDCAR_SLIDER_FRAME_H

#include <ode/ode.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A slider's position and its true rate. ODE's dJointGetSliderPositionRate
/// projects only the two centres of mass' velocities on the axis and leaves
/// out the rotation terms: while the bodies turn together (a car body
/// pitching on a prismatic suspension whose carrier is far from the body's
/// centre of mass) it is not the rate of dJointGetSliderPosition, and a
/// damper fed with it can put energy in. This measures the axis fixed in
/// the second body and a point fixed in each body, and differentiates
/// exactly: x = x0 + a . r, x' = (w2 x a) . r + a . r'.
typedef struct scSliderFrame {
  dJointID joint;
  dBodyID body1, body2; ///< the joint's bodies (body2 may be 0: the world)
  double axis2[3];      ///< slider axis in body2's frame (world if none)
  double point2[3];     ///< body1's centre at init, in body2's frame
  double x0;            ///< dJointGetSliderPosition at init [m]
} scSliderFrame;

/// Records the frame at the joint's current pose (call once, at rest or
/// not: x then continues from dJointGetSliderPosition).
void sc_slider_frame_init(scSliderFrame *f, dJointID slider);

/// Position [m] and its exact rate [m/s] now.
void sc_slider_frame_read(const scSliderFrame *f, double *x, double *v);

#ifdef __cplusplus
}
#endif

#endif
