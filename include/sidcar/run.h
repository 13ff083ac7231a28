/// @file run.h
/// A whole run in the library: static equilibrium, the start spins, then
/// the steps with the inputs applied before each, a recorded row at t = 0
/// and every `record_every` steps, a callback after each step (frames),
/// progress, and the divergence check. What `sidcar run`, the benchmarks
/// and the tests call; the caller owns the model, the sim, the inputs and
/// what the callbacks write.
#ifndef SIDCAR_RUN_H
#define SIDCAR_RUN_H

#include <signal.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Where a run is, for a progress callback.
typedef struct scRunProgress {
  bool settling;     ///< in the static equilibrium search (no steps yet)
  double sim_s;      ///< simulated time reached [s] (of the settle while
                     ///< settling)
  double total_s;    ///< simulated time of the whole run [s]
  double wall_s;     ///< wall time of the phase so far [s]
  double speed;      ///< settling: the fastest body's speed [m/s, rad/s]
  bool done;         ///< the phase's last report
} scRunProgress;

typedef struct scRunOptions {
  double duration_s;         ///< simulated time after t = 0 [s], > 0
  long record_every;         ///< a row every N steps (and at t = 0), >= 1
  bool settle;               ///< static equilibrium before t = 0
  /// The sim was set from a saved state (sidcar/sim_state.h) after its
  /// inputs at t = 0 were applied: the state holds what they and the
  /// settle did, so neither is done again (settle is ignored).
  bool from_state;
  const scSimInputs *inputs; ///< set before the settle and each step, or NULL
  /// After the settle (or the saved state), before the spins: the vehicle
  /// set rolling at roll_speed [m/s] (sc_sim_roll).
  bool roll;
  double roll_speed;
  void *user;                ///< handed to the callbacks
  /// A row at t = 0 and every record_every steps (NULL: none). False
  /// (message in err) ends the run with SC_RUN_FAILED.
  bool (*row)(void *user, const scSim *s, scError *err);
  /// Once, after the settle (or at once without one), before the spins
  /// and the row at t = 0: where the settled state is saved
  /// (sidcar/sim_state.h). NULL: none. False ends the run (SC_RUN_FAILED).
  bool (*settled)(void *user, scSim *s, scError *err);
  /// After every step, and once at t = 0 (frames decide themselves).
  bool (*step)(void *user, const scSim *s, scError *err);
  /// About every progress_every_s of wall time, and at the end.
  void (*progress)(void *user, const scRunProgress *p);
  double progress_every_s;   ///< [s] of wall time; 0: 0.5
  /// Set (nonzero) from outside, e.g. a signal handler, to stop the run
  /// after the current step (or 0.01 s of settle): SC_RUN_INTERRUPTED.
  /// NULL: never.
  const volatile sig_atomic_t *cancel;
} scRunOptions;

typedef enum scRunStatus {
  SC_RUN_OK = 0,
  SC_RUN_DIVERGED,       ///< a step left the finite or plausible state
  SC_RUN_SETTLE_FAILED,  ///< no static equilibrium
  SC_RUN_FAILED,         ///< a spin or a callback failed
  SC_RUN_INTERRUPTED,    ///< *cancel was set (the rows so far recorded)
} scRunStatus;

typedef struct scRunResult {
  scRunStatus status;
  long steps;            ///< steps taken after t = 0
  long rows;             ///< rows recorded (the row callback's calls)
  double settle_wall_s;  ///< wall time of the static equilibrium [s]
  double settle_s;       ///< its simulated time [s]
  double settle_speed;   ///< the fastest body's speed at its end [m/s]
  double run_wall_s;     ///< wall time of the steps and callbacks [s]
  scError error;         ///< why, when not SC_RUN_OK
} scRunResult;

/// A run's defaults: record_every 10, settle on, duration the scenario's
/// (else 1 s), its initial speed (roll); dt the scenario's (else 1e-4 s)
/// and its road slope (a ground plane) in *so. sc = NULL: no scenario.
void sc_run_defaults(const scScenario *sc, scSimOptions *so,
                     scRunOptions *ro);

/// Couples the sim's options to the run's: accelerations are the mean
/// over a row's steps (at most 10000), so a row holds the mean since the
/// previous one (a boxcar: motion faster than the rows does not alias).
void sc_run_couple(scSimOptions *so, const scRunOptions *ro);

/// The rows a whole run of `o` at time step dt_s records: the one at t = 0
/// and one every record_every of its llround(duration_s / dt_s) steps
/// (fewer if it stops early).
long sc_run_rows(const scRunOptions *o, double dt_s);

/// Runs `s` (made with the coupled options). A profile set on the sim
/// (sc_sim_set_profile) is zeroed after the settle: it times the run. True for SC_RUN_OK; else
/// r->status and r->error say what ended it (a diverged run's rows up to
/// then were recorded).
bool sc_run(scSim *s, const scRunOptions *o, scRunResult *r);

#ifdef __cplusplus
}
#endif

#endif
