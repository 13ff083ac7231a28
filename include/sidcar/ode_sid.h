/// @file ode_sid.h
/// SID force elements on ODE: the "plugin" face. Usable from any ODE program
/// on its own dBodyID / dJointID, with no URDF and no sidcar model. Each
/// element reads ODE state, advances its SID states, and adds forces or
/// torques; call them before every dWorldStep (ODE clears its force
/// accumulators in each step), directly or through a scForceRegistry.
///
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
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
} scChannel;

// ---------------------------------------------------------------------------
// SID on a joint axis: hinge (torsion) or slider (axial force)

typedef struct scAxisSid {
  dJointID joint;            ///< a hinge or a slider joint
  bool slider;               ///< true for a slider (set by init)
  double offset;             ///< joint position where x = 0 [rad or m]
  const scSidParams *params; ///< not owned: must outlive the element
  scSidState state;          ///< SID state of the channel
  scChannel channel;         ///< values of the last apply
} scAxisSid;

/// Attaches SID to a hinge or slider. x = joint position - offset; the
/// element adds -f along the axis (dJointAddHingeTorque /
/// dJointAddSliderForce). Fails for another joint type or bad params.
bool sc_axis_sid_init(scAxisSid *e, dJointID joint, const scSidParams *p,
                      double offset, scError *err);

/// Reads the joint, steps SID over dt [s], adds the torque or force.
void sc_axis_sid_apply(scAxisSid *e, double dt);

/// Initialises the state as settled at the joint's current deflection.
void sc_axis_sid_settle(scAxisSid *e);

// ---------------------------------------------------------------------------
// 6-DOF SID bushing between two bodies (or a body and the world)

/// Definition of a bushing. Channels 0..2: translation of frame 2 relative
/// to frame 1 along frame 1's axes; 3..5: rotation vector (log map) of
/// frame 2 relative to frame 1, in frame 1's axes — no gimbal lock.
typedef struct scBushingDef {
  dBodyID body1;             ///< 0 = the world
  dBodyID body2;             ///< must not be 0
  double pos1[3], quat1[4];  ///< frame 1 in body1's frame (world frame if
                             ///< body1 = 0): position [m], quaternion w,x,y,z
  double pos2[3], quat2[4];  ///< frame 2 in body2's frame
  const scSidParams *channel[6]; ///< not owned: must outlive the element
} scBushingDef;

typedef struct scOdeBushing {
  scBushingDef def;
  scSidState state[6];
  scChannel channel[6];      ///< values of the last apply
  double force_world[3];     ///< force on body2 in the last apply [N]
  double torque_world[3];    ///< torque on body2 (about frame 2) [N m]
} scOdeBushing;

/// Frames that coincide at the current poses: given frame 1 (in body1),
/// computes frame 2 in body2's frame so that the bushing starts undeflected.
void sc_ode_bushing_frame2_from_frame1(scBushingDef *def);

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

scForceRegistry *sc_force_registry_create(void);
void sc_force_registry_destroy(scForceRegistry *r);

/// Registers a callback; `name` (copied) names it in recordings. The
/// element exposes `nchannel` channels (may be 0) with these names (e.g.
/// "z", "rx"; copied) and kinds. Returns the entry index, -1 on failure.
int sc_force_registry_add(scForceRegistry *r, const char *name, scForceFn fn,
                          void *element, const scChannel *channels,
                          int nchannel, const char *const *channel_names,
                          const scChannelKind *kinds);

/// Shorthands for the built-in elements.
int sc_force_registry_add_axis_sid(scForceRegistry *r, const char *name,
                                   scAxisSid *e);
int sc_force_registry_add_bushing(scForceRegistry *r, const char *name,
                                  scOdeBushing *b);

/// Runs every callback in registration order (call before dWorldStep).
void sc_force_registry_apply(scForceRegistry *r, double dt);

/// Introspection for recorders.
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
