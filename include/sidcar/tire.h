/// @file tire.h
/// The slip-based tire on ODE: a wheel body rolling on a road plane, usable
/// from any ODE program (the law: sidcar/tire_law.h; docs/tire.md).
#ifndef SIDCAR_TIRE_H
#define SIDCAR_TIRE_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/tire_law.h"

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------------------
// ODE face: a wheel body on a road plane n . x = d (no collision geom).

typedef struct scOdeTire {
  dBodyID wheel;
  double axle_body[3];    ///< spin axis in the wheel body's frame (unit)
  double normal[3];       ///< road plane normal, world (unit)
  double offset;          ///< plane n . x = offset [m]
  const scTireParams *params; ///< not owned
  scTireState state;
  double contact[3];      ///< contact point of the last step (world)
  double rolling_torque;  ///< rolling resistance torque applied [N m]
} scOdeTire;

/// Sets the element up (state zero). Fails with a message when params are
/// invalid or wheel is 0.
bool sc_ode_tire_init(scOdeTire *t, dBodyID wheel, const double axle_body[3],
                      const double normal[3], double offset,
                      const scTireParams *p, const char **why);

/// Reads the wheel's state, steps the tire over dt, and adds the contact
/// force (Fz n + Fx l + Fy t) at the contact point and the rolling
/// resistance torque about the axle to the wheel body.
void sc_ode_tire_apply(scOdeTire *t, double dt);

#ifdef __cplusplus
}
#endif

#endif
