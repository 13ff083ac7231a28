// The damping cap of the ODE elements: a damping force applied explicitly
// over a step must not reverse the motion it damps. SID's damping goes as
// sqrt(|v|) near rest, whose slope is infinite: below a small |v| the
// explicit step overshoots and the motion chatters instead of coming to
// rest (docs/sid.md, "SID in free motion"). The cap limits |f_d| to
// |v| / (mobility dt), the force that stops the coordinate within the step
// (ODE's joint friction does the same inside the solver), with the
// mobility of the two bodies free of every other constraint. Constraints
// only lower a coordinate's mobility (they add inertia to it), so this
// mobility is an upper bound and the cap a lower bound of the true stop:
// always stable, but it can take damping that the constrained coordinate
// could bear. Hence it acts only on the laws that need it: SC_SID_REVERSAL,
// whose y persists at rest, and SC_SID_TRACKING, a viscous k_s tg / w_hat
// that reaches k_s tg / omega_1 on a slow motion; the paper's y fades as
// the motion stops (its overshoots stay brief, near reversals) and the
// ladder is linear.
#ifndef SIDCAR_ODE_DAMPING_CAP_H
#define SIDCAR_ODE_DAMPING_CAP_H

#include <ode/ode.h>

#include "sidcar/sid.h"

/// Mobility [1/kg] of body b's point p (world) along the unit direction d
/// (world) under a force there: 1/m + (r x d) . I^-1 (r x d), r from the
/// body's centre of mass; 0 for the world (b = 0).
double sc_ode_point_mobility(dBodyID b, const double p[3], const double d[3]);

/// Mobility [1/(kg m^2)] of body b's rotation about the unit axis a (world)
/// under a pure torque: a . I^-1 a; 0 for the world (b = 0).
double sc_ode_turn_mobility(dBodyID b, const double a[3]);

/// For SC_SID_REVERSAL and SC_SID_TRACKING, f_d limited to |v| / (mobility dt) (same sign):
/// what stops a coordinate of that mobility [1/kg or 1/(kg m^2)] moving at
/// v within dt [s]; f_d itself for the other schemes, and for mobility 0
/// (both ends fixed: nothing moves).
double sc_ode_damping_cap(const scSidParams *p, double f_d, double v,
                          double mobility, double dt);

/// f_d limited to |v| / (mobility dt) whatever the scheme: the cap of a
/// settle's viscous step (sc_sid_relax_step), f_d itself for mobility 0.
double sc_ode_damping_limit(double f_d, double v, double mobility, double dt);

/// One SID channel's force at x, v over dt [s], its damping capped for a
/// coordinate of this mobility: the settle's viscous step (relaxing) with
/// sc_ode_damping_limit, else the law's step with sc_ode_damping_cap; total
/// = spring + damping. What every ODE element with SID channels applies.
scSidForce sc_ode_sid_force(const scSidParams *p, scSidState *s, double x,
                            double v, double mobility, double dt,
                            bool relaxing);

#endif
