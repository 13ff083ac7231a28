/// @file ode_shaft.h
/// A half-shaft as a torsional SID element between two ODE bodies: a
/// massless shaft with ideal constant-velocity joints and a plunging inner
/// joint. It carries no force, only a torque about its own axis
///   s = (p2 - p1) / |p2 - p1|,
/// p1 the inner joint centre (a point fixed in body 1), p2 the outer one
/// (fixed in body 2), taken anew at every apply. The CV joints pass the
/// relative rotation about s, so the twist rate is exactly
///   v = (w2 - w1) . s   [rad/s]
/// and the twist x [rad] is its time integral (no wrap: any number of
/// turns). The torque is the SID force of the channel, T = f(x, v) [N m]:
/// +T s goes on body 1 and -T s on body 2 (restoring: a positive twist is
/// body 2 turned ahead of body 1 about s). Momentum is conserved exactly
/// and the power on the bodies is -T v. docs/ode-elements.md.
#ifndef SIDCAR_ODE_SHAFT_H
#define SIDCAR_ODE_SHAFT_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/force_registry.h"
#include "sidcar/ode_channel.h"
#include "sidcar/sid.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scShaftDef {
  dBodyID body1;             ///< inner side (the side gear); 0 = the world
  dBodyID body2;             ///< outer side (the hub); not 0, nor body1
  double point1[3];          ///< inner joint centre in body1's frame
                             ///< (world frame for body1 = 0) [m]
  double point2[3];          ///< outer joint centre in body2's frame [m]
  const scSidParams *params; ///< not owned: must outlive the element
} scShaftDef;

typedef struct scOdeShaft {
  scShaftDef def;
  scSidState state;     ///< SID state of the twist channel
  scChannel channel;    ///< x = twist [rad], v = twist rate [rad/s],
                        ///< total = the torque T [N m] of the last apply
  double axis[3];       ///< s of the last apply, world frame (unit)
  double dissipated;    ///< work of the SID damping term on the bodies
                        ///< over the steps done so far [J]
  /// The twist adds, at each apply, dt_last times the rate read then: that
  /// rate is the one ODE rotated the bodies with in the last step (ODE
  /// updates velocities first, then positions with the new ones).
  double dt_last;       ///< dt of the last apply [s]; 0 before the first
  double rate_last;     ///< v of the last apply [rad/s]
  bool relaxing;        ///< true: sc_sid_relax_step, no state (a search
                        ///< of the static equilibrium)
  double mobility;      ///< the damping cap's bound on the twist's mobility
                        ///< (src/ode/damping_cap.h), at init
} scOdeShaft;

/// Checks and copies the definition; the twist starts at 0 and the state
/// at zero. Fails, with a message starting "shaft: ", if body2 is 0 or
/// equals body1, a point is not finite, the two joint centres coincide
/// (closer than 1e-9 m) now, or the params are NULL or fail sc_sid_validate.
bool sc_ode_shaft_init(scOdeShaft *e, const scShaftDef *def, scError *err);

/// The shaft axis s (unit, world) and the twist rate [rad/s] now, with no
/// stepping.
void sc_ode_shaft_rate(const scOdeShaft *e, double s[3], double *rate);

/// Advances the twist over the last step, steps SID over dt [s] and adds
/// the torques. Call before every dWorldStep. If you set body velocities
/// between a step and the next apply, call sc_ode_shaft_restart first.
void sc_ode_shaft_apply(scOdeShaft *e, double dt);

/// Forgets the last step (velocities were set by hand: a restart); the
/// twist and the SID state stay.
void sc_ode_shaft_restart(scOdeShaft *e);

/// Settles the SID state at the current twist (as if it had rested there
/// for ever), restarts, and zeroes the dissipated work.
void sc_ode_shaft_settle(scOdeShaft *e);

/// Registers the shaft: one angular channel "twist".
int sc_force_registry_add_shaft(scForceRegistry *r, const char *name,
                                scOdeShaft *e);

#ifdef __cplusplus
}
#endif

#endif
