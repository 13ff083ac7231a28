/// @file ode_engine_reduced.h
/// A reciprocating engine's pistons and con-rods as reduced coordinates of
/// its crank angle, on plain ODE bodies: only the block and the
/// crankshaft (on its hinge) are dynamic. Each cylinder is an exact
/// slider-crank (sidcar/slider_crank.h) in the block's body frame. Before
/// every dWorldStep, sc_ode_engine_reduced_apply
///   - sets the crankshaft's inertia about its axis to its own plus
///     J(theta) = sum m |dr/dtheta|^2 + I_rod (dbeta/dtheta)^2 of the
///     pistons and con-rods, so J(theta) alpha is in ODE's implicit step;
///   - puts on the crank the generalised force of everything else, the
///     -dJ/dtheta omega^2 / 2 inertia term, gravity, the gas forces and the
///     block's motion (Coriolis, centripetal, angular acceleration);
///   - puts on the block the rest of their inertial (shaking) forces and
///     moments, the gravity moment and the reaction of the crank torque,
///     so that the block and crank together receive the parts' whole
///     wrench: their mass rides on the block's ODE body (the caller adds
///     it there at theta 0) and these forces move it where the parts are;
///   - places the parts' kinematic ODE bodies (optional) where the crank
///     angle puts them, with their velocities, for drawing and recording.
/// The alpha-dependent part of the forces on the block is taken with the
/// crank's angular acceleration of the last step (docs/engine.md: why
/// that is stable and how small it is).
#ifndef SIDCAR_ODE_ENGINE_REDUCED_H
#define SIDCAR_ODE_ENGINE_REDUCED_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/engine.h"
#include "sidcar/error.h"
#include "sidcar/slider_crank.h"

#ifdef __cplusplus
extern "C" {
#endif

/// One cylinder's parts, in the block's body frame at crank angle 0.
typedef struct scReducedCylinder {
  scSliderCrank geom;       ///< the slider-crank (frame: the block body's)
  double piston_mass;       ///< [kg]
  double rod_mass;          ///< [kg]
  double rod_inertia[9];    ///< about its COM, block axes at theta 0
                            ///< [kg m^2] (row-major 3x3)
  dBodyID piston_body;      ///< kinematic, placed each step; 0: none
  dBodyID rod_body;         ///< kinematic, placed each step; 0: none
  double piston_q0[4];      ///< their orientations in the block body frame
  double rod_q0[4];         ///< at theta 0 (w, x, y, z)
} scReducedCylinder;

typedef struct scOdeEngineReduced {
  dJointID crank;           ///< hinge: body 1 crankshaft, body 2 block
  dBodyID crank_body, block_body;
  int ncyl;
  scReducedCylinder cyl[SC_ENGINE_MAX_CYL];
  dMass crank_mass;         ///< the crankshaft's own mass
  double crank_axis[3];     ///< the crank axis in the crankshaft's frame
  bool have_last;           ///< omega_last, w_last valid
  double omega_last;        ///< crank speed at the last apply [rad/s]
  double w_last[3];         ///< block angular velocity then, block axes
  double alpha;             ///< crank angular acceleration used [rad/s^2]
  double inertia;           ///< J(theta) of the last apply [kg m^2]
  double torque;            ///< generalised force put on the crank [N m]
  double gas_torque;        ///< its gas part, -sum F dslide/dtheta [N m]
  double slide[SC_ENGINE_MAX_CYL]; ///< piston travel at the last apply [m]
  double gas_applied[SC_ENGINE_MAX_CYL]; ///< gas forces then [N]
  double gas_work;          ///< by the gas on the pistons relative to the
                            ///< block [J], booked as force x travel
} scOdeEngineReduced;

/// Takes the crank hinge (body 1 the crankshaft, body 2 the block, not the
/// world) and ncyl cylinders (geometries in the block body's frame,
/// completed here with sc_slider_crank_init). False with a message
/// starting "engine: " on a bad hinge or geometry.
bool sc_ode_engine_reduced_init(scOdeEngineReduced *r, dJointID crank,
                                const scReducedCylinder cyl[], int ncyl,
                                scError *err);

/// Applies the parts' forces for a step of dt [s] with the gas forces
/// gas[c] [N] (positive pushes the piston towards the crank; NULL: none)
/// and places their kinematic bodies. Call before every dWorldStep, after
/// the crank torques; `forces` false (a static settle, the crank held):
/// only the inertia and the kinematic bodies.
void sc_ode_engine_reduced_apply(scOdeEngineReduced *r, const double gas[],
                                 double dt, bool forces);

#ifdef __cplusplus
}
#endif

#endif
