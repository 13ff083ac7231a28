/// @file ode_sid.h
/// SID force elements on ODE: the "plugin" face. Usable from any ODE program
/// on its own dBodyID / dJointID, with no URDF and no sidcar model. Each
/// element reads ODE state, advances its SID states, and adds forces or
/// torques; call them before every dWorldStep (ODE clears its force
/// accumulators in each step), directly or through a scForceRegistry.
///
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations, conventions and what the elements do to vibration:
/// docs/ode-elements.md.
#ifndef SIDCAR_ODE_SID_H
#define SIDCAR_ODE_SID_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/sid.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What one channel did in the last step, for recording.
typedef struct scChannel {
  double x;       ///< deflection [m or rad]
  double v;       ///< deflection rate [m/s or rad/s]
  double spring;  ///< spl(x) [N or N m]
  double damping; ///< SID damping term [N or N m]
  double total;   ///< spring + damping: what the element applies [N or N m]
  double y;       ///< SID strain integral after the step [m s or rad s]:
                  ///< bounded only with omega_2 > 0 under a static preload
} scChannel;

// ---------------------------------------------------------------------------
// SID on a joint axis: hinge (torsion) or slider (axial force)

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

typedef struct scAxisSid {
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
} scAxisSid;

/// Attaches SID to a hinge or slider. x = joint position - offset (for a
/// hinge the continuous angle, which starts at dJointGetHingeAngle at init,
/// in (-pi, pi]); v = dJointGetHingeAngleRate / dJointGetSliderPositionRate.
/// The element adds -f along the axis (dJointAddHingeTorque /
/// dJointAddSliderForce: +axis on the joint's first body, -axis on the
/// second). The state starts at zero (sc_sid_state_zero). Fails, with a
/// message starting "axis sid: ", for a joint that is 0 or not a hinge or
/// slider, or bad params (p = NULL, or sc_sid_validate fails).
bool sc_axis_sid_init(scAxisSid *e, dJointID joint, const scSidParams *p,
                      double offset, scError *err);

/// Reads the joint, steps SID over dt [s], adds the torque or force.
void sc_axis_sid_apply(scAxisSid *e, double dt);

/// Initialises the state as settled at the joint's current deflection.
void sc_axis_sid_settle(scAxisSid *e);

// ---------------------------------------------------------------------------
// 6-DOF SID bushing between two bodies (or a body and the world)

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

// ---------------------------------------------------------------------------
// Per-step registry of force callbacks

/// A force callback: read state, advance internal states, add forces.
typedef void (*scForceFn)(void *element, double dt);

/// Unit kinds of a recorded channel.
typedef enum scChannelKind {
  SC_CHANNEL_LINEAR = 0,  ///< m, m/s, N
  SC_CHANNEL_ANGULAR = 1, ///< rad, rad/s, N m
} scChannelKind;

typedef struct scForceRegistry scForceRegistry;

/// An empty registry; NULL when out of memory.
scForceRegistry *sc_force_registry_create(void);
/// Frees the registry and its copies of names (not the elements); NULL ok.
void sc_force_registry_destroy(scForceRegistry *r);

/// Registers a callback; `name` (copied) names it in recordings. The
/// element exposes `nchannel` channels (may be 0) with these names (e.g.
/// "z", "rx"; copied) and kinds (NULL: all linear); `channels` points into
/// the element (read at each query, not copied). Returns the entry index,
/// -1 on failure (NULL r, fn or name, nchannel < 0, NULL channels or names
/// for nchannel > 0, out of memory).
int sc_force_registry_add(scForceRegistry *r, const char *name, scForceFn fn,
                          void *element, const scChannel *channels,
                          int nchannel, const char *const *channel_names,
                          const scChannelKind *kinds);

/// Shorthands for the built-in elements: an axis SID has one channel "x"
/// (linear for a slider, angular for a hinge); a bushing has six, "x", "y",
/// "z" (linear) and "rx", "ry", "rz" (angular).
int sc_force_registry_add_axis_sid(scForceRegistry *r, const char *name,
                                   scAxisSid *e);
int sc_force_registry_add_bushing(scForceRegistry *r, const char *name,
                                  scOdeBushing *b);

/// Runs every callback in registration order (call before dWorldStep).
void sc_force_registry_apply(scForceRegistry *r, double dt);

/// Introspection for recorders. Out-of-range indices give 0, NULL or
/// SC_CHANNEL_LINEAR.
int sc_force_registry_count(const scForceRegistry *r);
const char *sc_force_registry_name(const scForceRegistry *r, int i);
int sc_force_registry_channel_count(const scForceRegistry *r, int i);
const char *sc_force_registry_channel_name(const scForceRegistry *r, int i,
                                           int c);
scChannelKind sc_force_registry_channel_kind(const scForceRegistry *r, int i,
                                             int c);
const scChannel *sc_force_registry_channel(const scForceRegistry *r, int i,
                                           int c);

#ifdef __cplusplus
}
#endif

#endif
