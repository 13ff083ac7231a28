/// @file sim.h
/// The simulation: an ODE world built from a model, its force elements, the
/// step loop, static equilibrium, and the prescribed inputs. The model is
/// only read; everything a run changes lives in scSim (the data).
#ifndef SIDCAR_SIM_H
#define SIDCAR_SIM_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/model.h"
#include "sidcar/clutch.h"
#include "sidcar/ode_shaft.h"
#include "sidcar/ode_sid.h"
#include "sidcar/tire.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Options of a run.
typedef struct scSimOptions {
  double dt;            ///< time step [s], > 0
  double gravity[3];    ///< [m/s^2], world frame (z up)
  bool quickstep;       ///< dWorldQuickStep instead of dWorldStep
  int quickstep_iters;  ///< iterations of QuickStep
  double settle_max_s;  ///< longest static-equilibrium search [s] of
                        ///< simulated time
  double settle_speed;  ///< settled when every body moves slower than
                        ///< this [m/s, and rad/s per m of size... rad/s]
  double max_speed;     ///< a body faster than this [m/s] has diverged
  double max_rate;      ///< ... or spinning faster than this [rad/s]
  double erp, cfm;      ///< ODE's global error reduction and constraint
                        ///< force mixing; 0: ODE's defaults (0.2, 1e-10)
  bool ground;          ///< a ground plane through the world origin
  double slope_rad;     ///< ground inclination about the world y axis
                        ///< [rad]: the road rises towards +x
  double contact_mu;    ///< Coulomb friction of ground contacts [-]
  double contact_k;     ///< contact stiffness [N/m]
  double contact_c;     ///< contact damping [N s/m]
  /// Accelerations (every body's, the vehicle's) are the mean over this
  /// many steps, the velocity change over them: 1 (default) is the last
  /// step's. `sidcar run` sets its --record-every (at most 10000), so that
  /// a recorded row
  /// holds the mean since the previous row, a boxcar filter: motion faster
  /// than the rows (gear rattle, kHz bushing modes) does not alias into it.
  int accel_steps;
} scSimOptions;

/// dt 1e-4 s, gravity -9.81 z, dWorldStep, settle up to 30 s to 1e-6 m/s,
/// divergence at 1e3 m/s or 1e5 rad/s; no ground; contacts mu 1,
/// k 1e7 N/m, c 1e4 N s/m.
scSimOptions sc_sim_default_options(void);

typedef struct scSim scSim;

/// Builds the ODE world. Fails (NULL, message naming the element) if the
/// model cannot be simulated: see sc_model_blocks_run.
scSim *sc_sim_create(const scModel *m, const scSimOptions *o, scError *err);
void sc_sim_destroy(scSim *s);

/// Static equilibrium before t = 0: settles the model under gravity and
/// preloads with the drives at their current positions, then zeroes every
/// velocity and sets each SID state settled at its deflection. Fails if it
/// does not settle within settle_max_s.
bool sc_sim_settle(scSim *s, scError *err);

/// Called while sc_sim_settle relaxes the model, every 0.01 s of its
/// simulated time: the time so far [s] and the fastest body's speed [m/s
/// or rad/s] (progress for long settles). Returning false stops the
/// settle, which then fails with "interrupted". NULL: none.
typedef bool (*scSettleMonitor)(void *user, double settle_s, double speed);
void sc_sim_set_settle_monitor(scSim *s, scSettleMonitor fn, void *user);

/// What the last sc_sim_settle took: simulated time [s] and the fastest
/// body's speed at its end [m/s or rad/s] (0 and 0 before any settle).
void sc_sim_settle_result(const scSim *s, double *settle_s, double *speed);

/// The force residual of this sim's last sc_sim_settle: over the moving
/// bodies, the largest net force in its last step (every force and
/// constraint force with gravity: m |dv| / dt) over the body's weight m g
/// [-]; 0 before a settle of its own (a state loaded, --no-settle).
double sc_sim_settle_force_residual(const scSim *s);

/// Index of the sidcar:sid named `name`, or -1.
int sc_sim_sid_index(const scSim *s, const char *name);

/// Index of the sidcar:crank_torque named `name`, or -1.
int sc_sim_crank_torque_index(const scSim *s, const char *name);

/// State of sidcar:tire `i` after the last step (load, slips, forces);
/// NULL if out of range.
const scTireState *sc_sim_tire_state(const scSim *s, int i);

/// Index of the sidcar:tire named `name`, or -1.
int sc_sim_tire_index(const scSim *s, const char *name);

/// Index of the sidcar:clutch named `name`, or -1.
int sc_sim_clutch_index(const scSim *s, const char *name);

/// State of sidcar:clutch `i` after the last step (slip, torque, locked,
/// friction work); NULL if out of range.
const scClutchState *sc_sim_clutch_state(const scSim *s, int i);

/// Index of the sidcar:brake named `name`, or -1.
int sc_sim_brake_index(const scSim *s, const char *name);

/// ODE state of sidcar:brake `i` after the last step (body 1 the parent,
/// body 2 the wheel: slip = parent - wheel rate, torque on the wheel);
/// NULL if out of range.
const scClutchState *sc_sim_brake_state(const scSim *s, int i);

/// sidcar:shaft `i` (twist, torque, axis, dissipated work); NULL if out of
/// range.
const scOdeShaft *sc_sim_shaft(const scSim *s, int i);

/// Index of the sidcar:shaft named `name`, or -1.
int sc_sim_shaft_index(const scSim *s, const char *name);

/// The input vector (as MuJoCo's ctrl): every kind declares its named
/// inputs when the sim is built; a name resolves to an id once, values are
/// set by id and act from the next step on. The names (docs/scenarios.md):
///   drive.<drive joint> [m or rad] (and drive.<joint>.rate, its rate)
///   offset.<sidcar:sid> [m or rad]      zero position of the spring
///   crank_torque.<name> [N m]           mean torque
///   clutch.<name> [-]                   engagement 0..1 (1 at the start)
///   gear [-]                            selected gear, 0 neutral
///   brake.<name> [-]                    0..1 of torque_max (0 at the start)
///   <engine>.starter|fuel|throttle|governor|fuel_cmd|dyno, and for the
///   first engine also without "<engine>."      (sidcar/sim_engine.h)
///   torque.<link>.x|y|z [N m]           external torque in the link frame
typedef struct scSimInputDef {
  const char *name;   ///< e.g. "clutch.main"
  const char *alias;  ///< a second name, or NULL
  const char *unit;   ///< e.g. "-", "m", "N*m"
  double lo, hi;      ///< range: set values are clamped to it; a scenario
                      ///< value outside it is an error
  double start;       ///< the value at the start
  bool whole;         ///< whole numbers: a set value rounds to the nearest
  bool with_rate;     ///< also declares "<name>.rate" at id + 1: the time
                      ///< derivative a table gives (drives)
  /// Called by sc_sim_set_input with the new value when it acts at once
  /// (a gear selection engages its mesh before the next sc_sim_spin), or
  /// NULL: the kind reads the value in its step.
  void (*changed)(void *element, double value);
  void *element;      ///< handed to `changed`
} scSimInputDef;

/// Number of inputs; the id of the one named `name` (or its alias), -1 if
/// none; its definition (NULL for a bad id).
int sc_sim_input_count(const scSim *s);
int sc_sim_input_id(const scSim *s, const char *name);
const scSimInputDef *sc_sim_input_def(const scSim *s, int id);

/// False for the inputs a list summarises instead of naming one by one: a
/// drive's rate companion (".rate") and the per-link torque.<link>.x|y|z.
bool sc_sim_input_listed(const scSimInputDef *def);

/// Sets input `id` for the next steps, clamped to its range (rounded for
/// a whole one). False for a bad id or a value that is not finite (then
/// nothing changes) and when the value had to be clamped.
bool sc_sim_set_input(scSim *s, int id, double value);
/// The value of input `id` now (0 for a bad id).
double sc_sim_input_value(const scSim *s, int id);

/// Turns the mechanism that hinge `joint` drives at `rate` [rad/s] as one
/// rigid gear train: the joint's child (its parent must be fixed to the
/// world) and everything hinged to it (relative rates 0) or geared to it
/// (the ratios of the engaged sidcar:gear meshes, relative to their housing) or joined by an engaged sidcar:clutch (capacity >
/// 0 now) get the matching angular and linear velocities.
/// Deflections and SID states are not touched. Call it after
/// sc_sim_settle to start a run at speed. Fails for a joint that is not a
/// simulated hinge on the world.
bool sc_sim_spin(scSim *s, int joint, double rate, scError *err);

/// Sets a vehicle rolling at `speed` [m/s] (negative: backwards) along its
/// own x axis in the road's plane: every moving body translates with it,
/// and the tree joints take the smallest relative rates that keep every
/// loaded tire rolling without slip at its contact point and satisfy every
/// loop joint, engaged gear mesh and clutch, and half-shaft (no twist
/// rate): the wheels roll, the driveline turns through the differential
/// and, in gear with the clutch engaged, the crank at the matching speed;
/// a gearbox input in neutral stays at rest on its housing. Deflections
/// and SID states are not touched. Call it after sc_sim_settle. Fails
/// (message in err) without a vehicle (sc_sim_roll_check), beyond
/// |speed| 100 m/s, with no tire on the road, or when the constraints
/// contradict each other.
bool sc_sim_roll(scSim *s, double speed, scError *err);
/// Whether the model can be set rolling: a free root link with
/// sidcar:tire wheels, no sidcar:drive.
bool sc_sim_roll_check(const scSim *s, scError *err);

/// Adds a torque [N m] in world axes on the body of `link` for the next
/// step only (with its reaction nowhere: an external torque). Added before
/// sc_sim_settle, it acts throughout the settling: the static equilibrium
/// then includes it.
void sc_sim_add_link_torque(scSim *s, int link, const double torque[3]);

/// One step of dt: drives, force elements, joint damping, dWorldStep, then
/// the divergence check. False (message naming the time and the element
/// or body) if the state is no longer finite or runs away.
bool sc_sim_step(scSim *s, scError *err);

/// Wall time [s] of the parts of each step, summed while a profile is set
/// (sc_sim_set_profile; bench/global_car_bench.c).
typedef struct scSimProfile {
  double before;  ///< the kinds' before-step work (drives, contacts)
  double forces;  ///< the force callbacks and external torques
  double step;    ///< dWorldStep (or dWorldQuickStep)
  double after;   ///< the kinds' after-step reads (clutch, brake, gear, ...)
  double record;  ///< rows recorded by sc_run's row callback
} scSimProfile;

/// Sums the time of each step's parts into *p from now on (NULL: stop).
void sc_sim_set_profile(scSim *s, scSimProfile *p);

double sc_sim_time(const scSim *s);
long sc_sim_steps(const scSim *s);
const scModel *sc_sim_model(const scSim *s);

/// Force elements, for recording (channels of every SID element).
const scForceRegistry *sc_sim_forces(const scSim *s);

/// Recorded scalars other than force-element channels (engine speed,
/// cylinder pressures, ...): count, column name "element.quantity[unit]",
/// and where the value lives (valid for the life of the run).
int sc_sim_probe_count(const scSim *s);
const char *sc_sim_probe_name(const scSim *s, int i);
const double *sc_sim_probe_source(const scSim *s, int i);

/// Bushing `i` of the model (NULL if out of range).
const scOdeBushing *sc_sim_bushing(const scSim *s, int i);

/// SID element `i` on a joint axis (model.sid[i]; NULL if out of range).
const scOdeAxisSid *sc_sim_axis_sid(const scSim *s, int i);

/// World pose of one link now.
scPose sc_sim_link_pose(const scSim *s, int link);

/// World pose of every link (nlink entries).
void sc_sim_link_poses(const scSim *s, scPose *out);

/// World position [m], linear velocity [m/s] and acceleration [m/s^2] (of
/// the last step) of body `b`'s centre of mass; NULL pointers are skipped.
void sc_sim_body_motion(const scSim *s, int b, double pos[3], double vel[3],
                        double acc[3]);

/// Number of contact points in the last step.
int sc_sim_contact_count(const scSim *s);

/// Total mechanical energy [J] of the moving bodies: kinetic plus
/// gravitational potential (elastic energy not included).
double sc_sim_body_energy(const scSim *s);

/// Angular velocity [rad/s], world axes, of the body of `link` (0 for a
/// link fixed to the world).
void sc_sim_link_angular_velocity(const scSim *s, int link, double w[3]);

/// Total angular momentum [N m s], world axes, of the moving bodies about
/// the world point `about` [m].
void sc_sim_angular_momentum(const scSim *s, const double about[3],
                             double L[3]);

#ifdef __cplusplus
}
#endif

#endif
