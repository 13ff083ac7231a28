/// @file engine.h
/// A reciprocating engine's thermodynamics and controls, as a pure C layer
/// (libm only, no ODE): slider-crank kinematics, cylinder pressure from
/// crank angle (polytropic compression and expansion, Wiebe heat release,
/// gas exchange at constant pressures), friction mean effective pressure,
/// the starter's torque-speed line with its freewheel, and an idle-speed PI
/// governor. The ODE element (sidcar/ode_engine.h, src/ode/engine.c)
/// applies what this computes; a driveline model may use it with a rigid
/// crank. docs/engine.md.
///
/// Angles: the crank angle theta [rad] grows with the engine's rotation and
/// is 0 when cylinder 1 is at its firing top dead centre (TDC). A
/// cylinder's cycle angle phi in [-2 pi, 2 pi) is 0 at its own firing TDC:
/// [-2pi, -pi) intake, [-pi, 0) compression, [0, pi) expansion,
/// [pi, 2pi) exhaust (valve events at the dead centres).
#ifndef SIDCAR_ENGINE_H
#define SIDCAR_ENGINE_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { SC_ENGINE_MAX_CYL = 8, SC_ENGINE_TABLE = 3601 };

/// Every parameter, SI units. sc_engine_default gives a 1.4 l inline 4.
typedef struct scEngineParams {
  int ncyl;                  ///< cylinders, 1..8
  int firing_order[SC_ENGINE_MAX_CYL]; ///< cylinder numbers 1..ncyl
  double bore;               ///< [m]
  double stroke;             ///< [m] (crank radius r = stroke / 2)
  double conrod;             ///< con-rod length l, pin to pin [m]
  double compression_ratio;  ///< V_max / V_min [-], > 1
  double poly_n;             ///< polytropic exponent of the closed phase [-]
  double p_ambient;          ///< crankcase and exhaust-free reference [Pa]
  double p_exhaust;          ///< exhaust stroke pressure [Pa]
  double p_manifold_idle;    ///< manifold pressure at throttle 0 [Pa]
  double t_manifold;         ///< charge temperature at intake [K]
  double vol_eff;            ///< volumetric efficiency [-]
  double afr;                ///< stoichiometric air-fuel ratio [-]
  double lhv;                ///< fuel lower heating value [J/kg]
  double comb_eff;           ///< fraction of the fuel energy released [-]
  double wiebe_start;        ///< start of combustion, cycle angle [rad]
                             ///< (negative: before TDC)
  double wiebe_duration;     ///< combustion duration [rad]
  double wiebe_a, wiebe_m;   ///< Wiebe efficiency and form factors [-]
  double firing_speed;       ///< no firing below this crank speed [rad/s]
  double fmep0, fmep1, fmep2;///< fmep = fmep0 + fmep1 N + fmep2 N^2, N in
                             ///< 1000 rpm [Pa, Pa, Pa]
  double friction_smooth;    ///< friction torque ~ tanh(omega / this)
                             ///< near standstill [rad/s]
  double starter_stall;      ///< starter motor stall torque at the pinion
                             ///< [N m]
  double starter_free_speed; ///< starter no-load pinion speed [rad/s]
  double starter_ratio;      ///< ring gear teeth / pinion teeth [-]
  double idle_speed;         ///< governor set point [rad/s]
  double gov_kp;             ///< fuel fraction per rad/s of speed error
  double gov_ki;             ///< fuel fraction per rad of integrated error
  double gov_fuel_max;       ///< governor output limit [-], <= 1
} scEngineParams;

/// A 1.4 l inline 4 (76.5 x 75.6 mm, l 136 mm, 10.5:1), firing order
/// 1-3-4-2; the values and their sources are in docs/engine.md.
scEngineParams sc_engine_default(void);

/// The model: parameters checked, derived values and the heat-release
/// table. Written once by sc_engine_init, then only read.
typedef struct scEngine {
  scEngineParams p;
  double area;               ///< piston area [m^2]
  double r, lambda;          ///< crank radius [m], r / l [-]
  double v_disp, v_clear;    ///< swept and clearance volume per cylinder
  double fire_angle[SC_ENGINE_MAX_CYL]; ///< crank angle of each cylinder's
                             ///< firing TDC [rad, 0..4pi); index 0 = cyl 1
  double pin_angle[SC_ENGINE_MAX_CYL];  ///< crank pin angle: cylinder i is
                             ///< at TDC when theta + pin_angle = 0 mod 2pi
  /// g[k] = int from -pi to phi_k of V^(n-1) dx_b, phi_k = -pi + k * 2pi /
  /// (SC_ENGINE_TABLE - 1): the closed phase's heat-release integral per
  /// joule released.
  double g[SC_ENGINE_TABLE];
} scEngine;

/// Checks the parameters and builds the model. False with a message in
/// `why` (a static string naming the parameter) on bad input.
bool sc_engine_init(scEngine *e, const scEngineParams *p, const char **why);

/// Slider-crank: piston distance from TDC s [m] and ds/dalpha [m/rad] at
/// the cylinder's own crank angle alpha (0 at TDC).
void sc_engine_piston(const scEngine *e, double alpha, double *s,
                      double *ds_dalpha);
/// The cylinder's own crank angle for crank angle theta (cylinder index 0..).
double sc_engine_cyl_alpha(const scEngine *e, int cyl, double theta);
/// Its cycle angle in [-2pi, 2pi).
double sc_engine_cyl_phase(const scEngine *e, int cyl, double theta);
/// Cylinder volume [m^3] at the cylinder's crank angle alpha.
double sc_engine_volume(const scEngine *e, double alpha);

/// Manifold pressure [Pa] at throttle position 0..1.
double sc_engine_manifold(const scEngine *e, double throttle);
/// Heat released per cycle [J] at full fuel and this manifold pressure.
double sc_engine_heat_full(const scEngine *e, double p_manifold);
/// Cylinder pressure [Pa] at cycle angle phi with manifold pressure p_man
/// and heat q [J] released in this cycle (0: motored).
double sc_engine_pressure(const scEngine *e, double phi, double p_man,
                          double q);
/// Friction torque magnitude [N m] from fmep at crank speed omega
/// [rad/s], signed against omega and smoothed near 0.
double sc_engine_friction(const scEngine *e, double omega);
/// Starter torque on the crank [N m] at crank speed omega: the motor's
/// linear torque-speed line through the ring gear, 0 when the pinion
/// would overrun (freewheel) or when not engaged.
double sc_engine_starter(const scEngine *e, bool engaged, double omega);
/// Gas torque on the crank [N m] of one cylinder at pressure p [Pa] and
/// cylinder crank angle alpha: (p - p_ambient) A ds/dalpha.
double sc_engine_gas_torque(const scEngine *e, double p, double alpha);

/// Commands of one step.
typedef struct scEngineInputs {
  bool starter;     ///< starter engaged
  bool fuel;        ///< ignition and injection on
  double throttle;  ///< 0..1
  double governor;  ///< 1: idle governor on; 0: fuel fraction = `fuel_cmd`
  double fuel_cmd;  ///< fuel fraction [0..1] without the governor
} scEngineInputs;

/// Everything a run changes. Zero it (or sc_engine_state_reset) before use.
typedef struct scEngineState {
  double q[SC_ENGINE_MAX_CYL];     ///< heat of the cycle in progress [J]
  double phase_prev[SC_ENGINE_MAX_CYL];
  bool started;                    ///< phase_prev valid
  double gov_int;                  ///< governor integral of speed error
  double fuel;                     ///< last fuel fraction [-]
  long firings;                    ///< cycles fired so far
  double first_firing_theta;       ///< crank angle of the first firing
  bool fired;                      ///< any cylinder has fired
} scEngineState;

void sc_engine_state_reset(scEngineState *st);

/// Outputs of one evaluation.
typedef struct scEngineOutputs {
  double p[SC_ENGINE_MAX_CYL];      ///< cylinder pressures [Pa]
  double force[SC_ENGINE_MAX_CYL];  ///< (p - p_ambient) A: on the piston
                                    ///< away from the head [N]
  double gas_torque;                ///< sum over cylinders [N m]
  double starter_torque;            ///< on the crank [N m]
  double friction_torque;           ///< on the crank [N m] (signed)
  double p_manifold;                ///< [Pa]
  double fuel;                      ///< fuel fraction used [-]
} scEngineOutputs;

/// Advances the controls over dt [s] at crank angle theta [rad] and speed
/// omega [rad/s] (latching each cylinder's heat release at its spark) and
/// evaluates pressures and torques.
void sc_engine_update(const scEngine *e, scEngineState *st,
                      const scEngineInputs *in, double theta, double omega,
                      double dt, scEngineOutputs *out);

#ifdef __cplusplus
}
#endif

#endif
