/// @file bushing.h
/// The 6-DOF SID bushing between two ODE bodies (or a body and the world).
/// Call sc_ode_bushing_apply before every dWorldStep.
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations: docs/ode-elements.md. Included by sidcar/ode_sid.h.
#ifndef SIDCAR_BUSHING_H
#define SIDCAR_BUSHING_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/ode_channel.h"
#include "sidcar/sid.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Definition of a bushing. Frame 1 (A) is body1's pose times (pos1, quat1);
/// frame 2 (B) is body2's pose times (pos2, quat2). Channels 0..2 ("x",
/// "y", "z"): the translation d = R_A^T (p_B - p_A) of frame 2's origin
/// relative to frame 1's, along frame 1's axes [m]. Channels 3..5 ("rx",
/// "ry", "rz"): the rotation vector theta = log(R_A^T R_B) of frame 2
/// relative to frame 1 [rad] — no gimbal lock; its components are the same
/// in frame 1's and frame 2's axes (R_A^T R_B leaves it unchanged). |theta|
/// lies in [0, pi]: a twist through half a turn jumps from +pi n to -pi n
/// (no rubber bushing twists that far).
///
/// Rates: d' = R_A^T (v_B(p_B) - v_A(p_B)), where v_X(p) is the velocity of
/// the point p moving with body X; theta' = J_r^{-1}(theta) R_B^T (omega_B -
/// omega_A) (right Jacobian of SO(3)). Forces: with F (channels 0..2) and M
/// (3..5) the channels' totals, f = R_A F acts on body1 and -f on body2,
/// both at p_B (one line of action); the torque tau = R_B J_r^{-T}(theta) M
/// (conjugate to theta: M . theta' = tau . (omega_B - omega_A)) acts +tau on
/// body1 and -tau on body2. Linear and angular momentum are conserved
/// exactly and the elastic part is conservative.
typedef struct scBushingDef {
  dBodyID body1;             ///< 0 = the world
  dBodyID body2;             ///< must not be 0, nor body1
  double pos1[3], quat1[4];  ///< frame 1 in body1's frame (world frame if
                             ///< body1 = 0): position [m], quaternion w,x,y,z
  double pos2[3], quat2[4];  ///< frame 2 in body2's frame
  const scSidParams *channel[6]; ///< not owned: must outlive the element
} scBushingDef;

typedef struct scOdeBushing {
  scBushingDef def;          ///< a copy, quaternions normalised by init
  scSidState state[6];       ///< SID states of the six channels
  scChannel channel[6];      ///< values of the last apply
  double force_world[3];     ///< force on body2 in the last apply, acting
                             ///< at frame 2's origin [N] (body1: opposite)
  double torque_world[3];    ///< torque on body2 about frame 2's origin in
                             ///< the last apply [N m] (body1: opposite)
  bool relaxing;             ///< true: sc_sid_relax_step, no state (a
                             ///< search of the static equilibrium)
  double mobility[6];        ///< the damping cap's bound on each channel's
                             ///< mobility (src/ode/damping_cap.h), at init
  double point_world[3];     ///< frame 2's origin, where force_world acts,
                             ///< in the last apply [m]: with torque_world
                             ///< it gives the moment about any axis
} scOdeBushing;

/// Frames that coincide at the current poses: given frame 1 (in body1),
/// computes frame 2 in body2's frame so that the bushing starts undeflected.
void sc_ode_bushing_frame2_from_frame1(scBushingDef *def);

/// Copies the definition and zeroes the states. Fails, with a message that
/// names the part ("bushing: body2 must not be 0", "bushing: quat1 ...",
/// "bushing channel rz: loss tg(phi) must be ..."), if body2 is 0 or equals
/// body1, a position is not finite, a quaternion is not unit within 1e-6,
/// or a channel's params are NULL or do not pass sc_sid_validate.
bool sc_ode_bushing_init(scOdeBushing *b, const scBushingDef *def,
                         scError *err);

/// Deflections x[6] and rates v[6] at the current ODE state (no stepping).
void sc_ode_bushing_deflection(const scOdeBushing *b, double x[6],
                               double v[6]);

/// Reads the bodies, steps the six channels over dt [s], and adds equal and
/// opposite forces and torques on the two bodies at frame 2's origin.
void sc_ode_bushing_apply(scOdeBushing *b, double dt);

/// Initialises the six states as settled at the current deflection.
void sc_ode_bushing_settle(scOdeBushing *b);

#ifdef __cplusplus
}
#endif

#endif
