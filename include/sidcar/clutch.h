/// @file clutch.h
/// A dry friction clutch between two ODE bodies turning about a common
/// axis (flywheel and disc), usable from any ODE program. Stick and slip
/// are both done by an ODE angular motor (dJointCreateAMotor, one axis
/// fixed to body 1, target relative rate 0, dParamFMax = the torque
/// capacity): ODE's constraint solver applies whatever torque up to the
/// capacity brings the relative rate to zero at the end of the step, so
/// while slipping the clutch transmits exactly capacity * sign(slip), and it
/// sticks, exactly, as soon as the torque needed to hold it is within the
/// capacity. docs/clutch.md.
#ifndef SIDCAR_CLUTCH_H
#define SIDCAR_CLUTCH_H

#include <ode/ode.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/// What the clutch did in the last step.
typedef struct scClutchState {
  double capacity;    ///< torque capacity of the step [N m]
  double w1, w2;      ///< rates of body 1 and 2 about the axis [rad/s]
  double slip;        ///< w1 - w2 at the end of the step [rad/s]
  double torque;      ///< torque on body 2 about +axis [N m] (body 1 gets
                      ///< the opposite); positive: 1 drives 2
  double locked;      ///< 1 when |slip| <= lock_speed, else 0
  double dissipated;  ///< friction work since init [J]
} scClutchState;

typedef struct scOdeClutch {
  dJointID motor;         ///< the AMotor (owned: destroyed with the world
                          ///< or by sc_ode_clutch_destroy)
  dBodyID body1, body2;   ///< body1 may be 0: the world
  double axis_body1[3];   ///< the axis in body 1's frame (world frame for
                          ///< body1 = 0), unit
  double lock_speed;      ///< |slip| below which locked = 1 [rad/s]
  dJointFeedback fb;
  double slip_begin;      ///< slip at the start of the step [rad/s]
  scClutchState state;
} scOdeClutch;

/// Creates the motor between b1 and b2 about the world axis `axis` (which
/// turns with body 1). b1 = 0 is the world (a brake on a fixed housing):
/// the axis is then fixed in the world and w1 = 0. Capacity starts at 0,
/// with the motor disabled. False with a message for b2 = 0, b1 = b2 or a
/// zero axis.
bool sc_ode_clutch_init(scOdeClutch *c, dWorldID world, dBodyID b1,
                        dBodyID b2, const double axis[3], double lock_speed,
                        const char **why);

/// Sets the capacity [N m] (>= 0) for the next step and notes the slip at
/// its start: call before dWorldStep. At capacity 0 the motor is disabled
/// (dJointDisable): it adds no constraint row and nothing to the step.
void sc_ode_clutch_before_step(scOdeClutch *c, double capacity);

/// Reads the motor's torque and the rates after dWorldStep over dt [s];
/// adds the friction work (torque x mean slip x dt: exact for the step's
/// constant torque).
void sc_ode_clutch_after_step(scOdeClutch *c, double dt);

/// Destroys the motor (the world's destruction does it too).
void sc_ode_clutch_destroy(scOdeClutch *c);

/// Rates of the two bodies about the axis now [rad/s].
void sc_ode_clutch_rates(const scOdeClutch *c, double *w1, double *w2);

#ifdef __cplusplus
}
#endif

#endif
