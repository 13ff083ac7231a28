/// @file tire_law.h
/// The slip-based tire law (libm only; the ODE face is sidcar/tire.h). Law, conventions and
/// measured results: docs/tire.md.
///
/// Law (the simplified Magic Formula, Pacejka, Tire and Vehicle Dynamics,
/// 3rd ed., ch. 4; E = 0 by default):
///   Fx = D sin(Cx atan(Bx k)),  Fy = D sin(Cy atan(By tan a)),  D = mu Fz
/// with the slip stiffnesses proportional to the load:
///   Bx Cx D = cx Fz  (dFx/dk at k = 0),  By Cy D = cy Fz  (dFy/da at a = 0).
/// Combined slip: the resultant is limited to mu Fz (friction ellipse).
/// Relaxation: the slips are those of a contact-patch deflection u, v that
/// obey  du/dt = -Vsx - |Vx| u / sigma_x,  dv/dt = -Vsy - |Vx| v / sigma_y,
/// k = u / sigma_x, tan a = v / sigma_y: a first-order lag of the
/// kinematic slips with time constant sigma / |Vx| while rolling, and at
/// standstill the tire's longitudinal stiffness cx Fz / sigma_x (plus its
/// viscous damping c_x du/dt) holds the wheel.
#ifndef SIDCAR_TIRE_LAW_H
#define SIDCAR_TIRE_LAW_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scTireParams {
  double radius;      ///< unloaded radius [m], > 0
  double kz;          ///< radial (vertical) stiffness [N/m], > 0
  double cz;          ///< radial damping [N s/m], >= 0
  double mu;          ///< peak friction coefficient [-], > 0
  double cx;          ///< longitudinal slip stiffness / Fz [1/-], > 0
  double cy;          ///< cornering stiffness / Fz [1/rad], > 0
  double shape_x;     ///< Magic Formula C of Fx [-], in (0, 2)
  double shape_y;     ///< Magic Formula C of Fy [-], in (0, 2)
  double curv_x;      ///< Magic Formula E of Fx [-], <= 1
  double curv_y;      ///< Magic Formula E of Fy [-], <= 1
  double sigma_x;     ///< longitudinal relaxation length [m], > 0
  double sigma_y;     ///< lateral relaxation length [m], > 0
  double damping_x;   ///< viscous damping of the longitudinal deflection
                      ///< [N s/m], >= 0
  double rolling;     ///< rolling resistance coefficient [-], >= 0
  double v_roll;      ///< speed [m/s] over which rolling resistance
                      ///< ramps in (tanh), > 0
} scTireParams;

/// A passenger-car tire 205/55 R16 at about 4 kN: r 0.3 m, kz 2e5 N/m,
/// cz 200 N s/m, mu 1.0, cx 20, cy 10 /rad, C 1.65 / 1.3, E 0, sigma 0.3 /
/// 0.5 m, damping_x 0, rolling 0.01, v_roll 0.1 m/s (docs/tire.md).
scTireParams sc_tire_default_params(void);

/// "" if valid, else what is wrong ("'kz' must be > 0").
const char *sc_tire_validate(const scTireParams *p);

/// Pure longitudinal force [N] at slip ratio k and load fz >= 0 [N].
double sc_tire_fx(const scTireParams *p, double k, double fz);
/// Pure lateral force [N] at slip angle a [rad] (positive a gives positive
/// Fy: the force opposes the lateral sliding, see docs/tire.md).
double sc_tire_fy(const scTireParams *p, double a, double fz);

/// Mutable state and the values of the last step.
typedef struct scTireState {
  double u, v;        ///< contact-patch deflections [m] (relaxation states)
  double load;        ///< Fz [N]
  double kappa;       ///< lagged slip ratio u / sigma_x [-]
  double alpha;       ///< lagged slip angle atan(v / sigma_y) [rad]
  double kappa_kin;   ///< kinematic slip ratio -Vsx / max(|Vx|, eps) [-]
  double fx, fy;      ///< applied [N] (fx includes the damping term)
  double vx;          ///< hub speed along the road [m/s]
  double penetration; ///< radial deflection [m]
} scTireState;

/// Inputs of one step, in the contact frame.
typedef struct scTireKinematics {
  double penetration;  ///< radial deflection [m] (<= 0: no contact)
  double pen_rate;     ///< its rate [m/s]
  double vx;           ///< hub velocity along the longitudinal axis [m/s]
  double vsx, vsy;     ///< slip velocity of the wheel's contact point [m/s]
} scTireKinematics;

/// One step of dt [s]: advances u, v exactly over the step (the slip
/// velocities held), and computes load, Fx, Fy into st.
void sc_tire_step(const scTireParams *p, scTireState *st,
                  const scTireKinematics *k, double dt);

#ifdef __cplusplus
}
#endif

#endif
