/// @file sim_linear.h
/// The run's state as a vector, and the linearisation of its whole step
/// about a state by finite differences (`sidcar modes`, docs/modes.md).
/// Constraints, gravity, preloads and every force element are in the map
/// because it is the simulator's own step.
///
/// The state of the moving bodies (those ODE integrates: not the world,
/// not a drive's kinematic body) in tangent coordinates, 12 a body in the
/// order of the model's bodies: the centre of mass's displacement [m], the
/// rotation vector of R R0^T [rad], the change of linear velocity [m/s]
/// and of angular velocity [rad/s], all in world axes; then the element
/// kinds' own coordinates (scSimKind.coords, sidcar/sim_kind.h: each
/// tire's contact-patch deflections u, v [m], each shaft's twist [rad]),
/// states a step carries that no pose gives. A state a coordinate refers
/// to (where a tire's patch is anchored on the road, a twist's zero, a
/// drivetrain's angle) is a motion of zero frequency: the map has an
/// eigenvalue 1 for each.
#ifndef SIDCAR_SIM_LINEAR_H
#define SIDCAR_SIM_LINEAR_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The state's size: 12 x sc_sim_moving_count plus the kinds' coordinates.
int sc_sim_linear_size(const scSim *s);

/// Number of moving bodies; the model body index of the k-th (or -1).
int sc_sim_moving_count(const scSim *s);
int sc_sim_moving_body(const scSim *s, int k);

/// A copy of every body's pose and velocities (13 doubles a body of the
/// model: position, quaternion w x y z, linear, angular velocity), for
/// sc_sim_state_restore. NULL when out of memory. Free with free().
double *sc_sim_state_save(const scSim *s);

/// Puts every body back as saved (same model); forces accumulated for
/// the next step are cleared.
void sc_sim_state_restore(scSim *s, const double *saved);

/// Locks a hinge or slider joint of the model at its present position:
/// both ODE stops there (ODE freezes a joint whose stops coincide and
/// corrects a drift with the stop ERP). False (message naming the joint)
/// for a joint with no ODE hinge or slider (fixed, floating, driven).
bool sc_sim_lock_joint(scSim *s, int joint, scError *err);

/// Holds model body `body` where it is: kinematic (ODE integrates it no
/// more), at rest. It then leaves the moving bodies (and the state).
void sc_sim_hold_body(scSim *s, int body);

/// Holds every sidcar:engine as the static settle does: nothing applied,
/// the crank held by its static friction (an engine at rest, ignition off).
void sc_sim_hold_engines(scSim *s);

/// The step map's Jacobian about the present state: A (n x n, n =
/// sc_sim_linear_size, row-major) with dz1 = A dz0 for a step of dt from
/// a perturbed state, by central differences of `eps` in each tangent
/// component (m, rad, m/s, rad/s alike). Each evaluation starts from the
/// saved state (the bodies and every kind's run state, as --save-state
/// keeps them), which is put back at the end. Fails if a step fails, or
/// if two steps from the same state differ (the message names the body).
bool sc_sim_step_jacobian(scSim *s, double eps, double *A, scError *err);

#ifdef __cplusplus
}
#endif

#endif
