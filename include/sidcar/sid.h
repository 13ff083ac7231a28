/// @file sid.h
/// The SID law (Strain Integral Damping), one channel: parameters, state and
/// one time step. Needs libm only; knows nothing of ODE.
///
/// Force, eq. (27):  f = spl(x) + k_s tg(phi) sign(v) sqrt(|y v|)
/// Strain integral, eq. (18):  dy/dt = -omega_1 y + (x - zbar)
/// Moving average, eq. (19)-(21), (25):
///   dz/dt = -omega_2 z + x,  zbar = z omega_2 / max(1e-4, 1 - exp(-omega_2 t))
/// with sign(0) = 0. Units as in curve.h: m and N (or rad and N m).
#ifndef SIDCAR_SID_H
#define SIDCAR_SID_H

#include <math.h>
#include <stdbool.h>

#include "sidcar/curve.h"
#include "sidcar/error.h"
#include "sidcar/sid_ladder.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Which stiffness k_s drives the damping term of eq. (27).
typedef enum scSidStiffness {
  SC_SID_SECANT = 0,  ///< |(spl(x) - spl(0)) / x|; tangent at 0 for x -> 0
  SC_SID_TANGENT = 1, ///< |d spl / dx| at x
  SC_SID_FIXED = 2,   ///< the constant fixed_ks
} scSidStiffness;

/// How y and z are advanced over a step.
typedef enum scSidScheme {
  /// Exponential integration of the linear ODEs with x held over the step:
  /// exact for piecewise-constant x, stable for any omega * dt. Default.
  SC_SID_EXACT = 0,
  /// Explicit Euler in exactly the order of the paper's appendix script;
  /// reproduces it to round-off. Unstable for omega * dt > 2.
  SC_SID_PAPER = 1,
  /// SID with the strain integral restarted at each major reversal of the
  /// motion (docs/sid.md, "SID in free motion"): dy/dt = x - x_m, x_m
  /// the motion's mean from its last three major reversal points (the
  /// rest position until there are three), and y restarts (y minus its
  /// value at the extreme) when x has come back from its extreme by
  /// SC_SID_REVERSAL_RHO of the half-cycle's excursion. omega_2 is
  /// ignored, omega_1 acts only while the motion does not reverse (a sag,
  /// a creep): y keeps no constant part, so a mean offset cannot feed the
  /// damping, and the loop is the same at every frequency from the first
  /// cycles on, in free motion too.
  SC_SID_REVERSAL = 2,
  /// Not SID: the competitor, a generalised Maxwell (Prony) ladder of
  /// `states` arms fitted to a constant loss modulus k_s tg(phi) over the
  /// band [omega1, omega2] (sid_ladder.h): f = spl(x) + k_s tg(phi)
  /// sum_i a_i (x - u_i), linear in the motion (every tone of a
  /// multi-tone motion gets its own loss), its dynamic stiffness growing
  /// with frequency as a causal linear law's must (docs/sid.md).
  SC_SID_LADDER = 3,
  /// SID whose frequency is tracked, not integrated (docs/sid.md, "The
  /// tracking law"): f = spl(x) + k_s tg(phi) v / w_hat, w_hat the
  /// motion's frequency from the ratio of two running means,
  /// w_hat^4 = <v^2> / <y^2>, y the strain integral of x about its running
  /// mean m. For one tone y = -v / w^2, so the damping is exactly the
  /// paper's k_s tg sign(v) sqrt(|y v|), rate-independent; but no constant
  /// part of y can make it asymmetric (it only moves the estimate), so a
  /// mean offset cannot feed back and the law is stable in free motion for
  /// every tg(phi). m follows x at SC_SID_TRACKING_MEAN_RATE w_hat, y
  /// leaks at SC_SID_TRACKING_LEAK_RATE w_hat, the means follow at
  /// SC_SID_TRACKING_ESTIMATE_RATE w_hat. omega_1 (> 0) is the lowest
  /// frequency it tracks: below it the damping is the viscous
  /// k_s tg / omega_1. omega_2 is ignored.
  SC_SID_TRACKING = 4,
  /// Not SID: a linear spring-damper baseline, f = spl(x) + c v with
  /// c = k_s(0) tg(phi) / SC_SID_VISCOUS_OMEGA (k_s at x = 0 by the
  /// stiffness choice), y and z not advanced (damping = 0 at v = 0, so
  /// static equilibria are the same). For benchmarks (SID against a
  /// spring-damper on the same model, bench/global_car_bench.c); not
  /// offered in URDF files.
  SC_SID_VISCOUS = 5,
} scSidScheme;

/// SC_SID_REVERSAL's major-reversal threshold [-]: a retreat from the
/// half-cycle's extreme by more than this share of the half-cycle's
/// excursion is a reversal; ripple on a large motion below it is not.
#define SC_SID_REVERSAL_RHO 0.2

/// SC_SID_TRACKING's rate [-] of the running mean m, as a share of the
/// tracked frequency w_hat. Slow, so that the first half-cycles of a
/// motion released from a deflection do not drag the mean towards the
/// deflection (at 0.2 the first decay ratio was 1.6 % under-damped); a
/// preload change is followed with the time constant 1 / (0.05 w_hat).
#define SC_SID_TRACKING_MEAN_RATE 0.05

/// SC_SID_TRACKING's leak [-] of the strain integral y, as a share of
/// w_hat: the constant part a start leaves in y (X / w for a sine from
/// rest) decays at this rate, 1.3 % left after 3.5 cycles.
#define SC_SID_TRACKING_LEAK_RATE 0.2

/// SC_SID_TRACKING's rate [-] of the running means <v^2> and <y^2>, as a
/// share of w_hat: they follow an amplitude or frequency change within
/// about 1.6 cycles (e-fold) and ripple by about a 20th at 2 w.
#define SC_SID_TRACKING_ESTIMATE_RATE 0.1

/// Reference frequency [rad/s] of SC_SID_VISCOUS: 2 pi 10 Hz. A viscous
/// damper c = k tg(phi) / omega has the loss factor tg(phi) at this
/// frequency (and less below, more above it).
#define SC_SID_VISCOUS_OMEGA (2.0 * 3.14159265358979323846 * 10.0)

/// Parameters of one SID channel (part of the model: never written by a run).
typedef struct scSidParams {
  scCurve curve;            ///< backbone spl(x)
  double loss;              ///< tg(phi), loss factor [-], >= 0
  double omega1;            ///< strain-integral high-pass omega_1 [1/s], >= 0
  double omega2;            ///< moving-average rate omega_2 [1/s], >= 0;
                            ///< 0 switches the moving average off (zbar = 0)
  scSidStiffness stiffness; ///< k_s choice; default secant
  double fixed_ks;          ///< k_s for SC_SID_FIXED [N/m], >= 0
  scSidScheme scheme;       ///< integrator for y and z; default exact
  int states;               ///< SC_SID_LADDER's arms, 1..SC_SID_LADDER_MAX;
                            ///< default SC_SID_LADDER_STATES
} scSidParams;

/// Per-channel state (part of the run data). Zero-initialised = the paper's
/// start: y = 0, z = 0, element time 0. The cached coefficients belong to
/// the state so the step needs no exp() while dt and the omegas stay put.
typedef struct scSidState {
  double y;        ///< strain integral [m s]
  double z;        ///< moving-average integral [m s]
  double t;        ///< time since the element started [s]
  double decay2;   ///< exp(-omega_2 t) [-], kept by multiplication
  // cache, keyed by (dt, omega1, omega2); private
  double c_dt, c_omega1, c_omega2;
  double c_e1, c_phi1, c_e2, c_phi2;
  double c_visc;   ///< SC_SID_VISCOUS: c [N s/m]
  size_t c_table_hint; ///< last table interval (search start)
  bool started;    ///< false until the first step (decay2 then starts at 1)
  // SC_SID_REVERSAL: the last three major reversal points (rev[0] the
  // newest), the rest position, the current half-cycle's extreme and y
  // there, its direction (+1, -1; 0 before the motion starts) and how many
  // reversals are known (at most 3)
  double rev[3];   ///< [m or rad]
  double rest;     ///< [m or rad]
  double ext;      ///< [m or rad]
  double y_ext;    ///< [m s or rad s]
  int dir;
  int nrev;
  double t_rev;    ///< time since the last major reversal [s]
  double half;     ///< the last half-cycle's duration [s]
  // SC_SID_LADDER: the arms' lagging deflections u_i, and the fit (rates
  // [1/s], weights) and step factors, cached by (dt, omegas, states)
  double arm[SC_SID_LADDER_MAX]; ///< [m or rad]
  int c_states;
  double c_rate[SC_SID_LADDER_MAX], c_weight[SC_SID_LADDER_MAX];
  double c_ladder_e[SC_SID_LADDER_MAX], c_ladder_g[SC_SID_LADDER_MAX];
  // SC_SID_TRACKING (z is its running mean m [m or rad], y its strain
  // integral): the running means of v^2 and y^2 and the tracked frequency
  double ev;       ///< <v^2> [m^2/s^2 or rad^2/s^2]
  double ey;       ///< <y^2> [m^2 s^2 or rad^2 s^2]
  double west;     ///< w_hat [rad/s]; 0 until the means are known
} scSidState;

/// The force of one step, split into its parts.
typedef struct scSidForce {
  double spring;  ///< spl(x) [N]
  double damping; ///< k_s tg(phi) sign(v) sqrt(|y v|) [N]
  double total;   ///< spring + damping [N]
} scSidForce;

/// The parameters' rules have one owner, this file: the URDF parser
/// (sidcar:sid, a bushing's <channel>, sidcar:shaft) and `sidcar rig` read
/// the values, and leave names, defaults and checks to the functions below.

/// Names of the damping-stiffness choices, indexed by scSidStiffness,
/// NULL-terminated: "secant", "tangent", "fixed". A choice parser's index
/// is the enum value.
extern const char *const sc_sid_stiffness_names[];

/// Names of the schemes a model file or `sidcar rig --scheme` may choose,
/// indexed by scSidScheme, NULL-terminated: "exact", "paper", "reversal",
/// "ladder", "tracking".
/// SC_SID_VISCOUS (C API only) is not among them; sc_sid_scheme_name
/// names it "viscous".
extern const char *const sc_sid_scheme_names[];

/// The name of a stiffness choice, or NULL for a value outside the enum.
const char *sc_sid_stiffness_name(scSidStiffness s);

/// The name of a scheme ("exact", "paper", "reversal", "ladder",
/// "tracking", "viscous"), or NULL for a value
/// outside the enum.
const char *sc_sid_scheme_name(scSidScheme s);

/// The stiffness choice of that name; false (and *out untouched) for none.
bool sc_sid_stiffness_from_name(const char *name, scSidStiffness *out);

/// The scheme of that name, "viscous" included; false (and *out untouched)
/// for none.
bool sc_sid_scheme_from_name(const char *name, scSidScheme *out);

/// omega2 "not given": a parser sets scSidParams.omega2 to this before it
/// reads the value, and sc_sid_fill_defaults replaces it. NaN, which no
/// model file or command line can give (their numbers are finite).
#define SC_SID_UNSET NAN

/// Fills the defaults that depend on other parameters: omega_2 = omega_1
/// (eq. 26) where omega2 is SC_SID_UNSET (isnan). Call before validating.
void sc_sid_fill_defaults(scSidParams *p);

/// Defaults: a linear curve of stiffness k, loss tg(phi), omega_1 =
/// omega_2 = omega, secant stiffness, exact scheme, SC_SID_LADDER_STATES
/// arms should the scheme become the ladder.
scSidParams sc_sid_default(double k, double loss, double omega);

/// Checks every parameter: loss, omega1, omega2, stiffness, ks (with
/// SC_SID_FIXED), scheme, states and the band (with SC_SID_LADDER: 0 <
/// omega1 < omega2, the band fits with passive arms), then the curve (k of a linear curve, the stops,
/// the table). The message names the bad one as `before NAME after`, NAME
/// being its name in URDF and on the command line ("k", "loss", "omega1",
/// "omega2", "stiffness", "ks", "scheme", "states"): before = after = "'" gives
/// "'omega2' must be >= 0 (got -1)", before = "option --", after = "" gives
/// "option --omega2 must be >= 0 (got -1)". A stop or table fault is
/// sc_curve_validate's message. NULLs count as "".
bool sc_sid_validate_as(const scSidParams *p, const char *before,
                        const char *after, scError *err);

/// sc_sid_validate_as with plain names ("omega2 must be >= 0 (got -1)").
bool sc_sid_validate(const scSidParams *p, scError *err);

/// The paper's initial state (y = 0, z = 0, t = 0).
scSidState sc_sid_state_zero(void);

/// The state of an element that has rested at deflection x0 for ever: the
/// moving average equals x0 and y is at its equilibrium (0 with the moving
/// average, x0 / omega_1 without). Used after static equilibrium.
scSidState sc_sid_state_settled(const scSidParams *p, double x0);

/// The state of an element that starts (is built) at deflection x0 with no
/// history: the paper's zero state for its schemes (sc_sid_state_zero);
/// for SC_SID_REVERSAL at rest at x0 (its mean until reversals tell one:
/// a preloaded spring, sidcar:sid with an offset, starts deflected).
scSidState sc_sid_state_start(const scSidParams *p, double x0);

/// Advances the state over one step of dt [s] (> 0) from deflection x and
/// deflection rate v [m/s] (held over the step), and returns the force at
/// the new state, in the appendix's order: element time += dt, z, zbar, y,
/// then eq. (27).
scSidForce sc_sid_step(const scSidParams *p, scSidState *s, double x,
                       double v, double dt);

/// The step of a search of the static equilibrium (a settle), whatever the
/// scheme: a viscous damper, the backbone spl(x) and c v with
/// c = k_s(x) tg(phi) / SC_SID_VISCOUS_OMEGA, the loss factor tg(phi) at
/// 10 Hz (as SC_SID_VISCOUS, but with k_s at the deflection, as SID's
/// damping has it: a strut spring's k_s(0) is its rebound stop's). The
/// equilibrium is the springs' whatever the damping, and a viscous damper
/// holds no memory: the paper's sqrt(|y v|), whose y lags the motion by
/// 1 / omega_1, kept a creep of the global car's strut rods on their top
/// mounts that decayed at 2 1/s (docs/architecture.md). The state s is not
/// stepped (only its table search hint moves): afterwards it is put at rest
/// for the element's own scheme (sc_sid_state_settled). The caller limits
/// the damping to the one-step stop (src/ode/damping_cap.h,
/// sc_ode_damping_limit): at k dt^2 / m near its bound of 4, c dt / m alone
/// would be far above 2.
scSidForce sc_sid_relax_step(const scSidParams *p, scSidState *s, double x,
                             double v);

/// Damping stiffness k_s [N/m] at x for these parameters.
double sc_sid_damping_stiffness(const scSidParams *p, double x);

#ifdef __cplusplus
}
#endif

#endif
