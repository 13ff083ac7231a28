/// @file recorder.h
/// Records a run: channels.csv (a header of element.channel[unit] names,
/// first column time, then one row per recorded step) or channels.h5 (the
/// same columns in HDF5, sc_recorder_create_format) and summary.json
/// (what the run was: tool version, model and scenario with content
/// hashes, options, dt, the settle; static value, peak, RMS, maximum and
/// minimum with their times of every column; steps; and apart, in
/// `measured`, wall times, real-time factor and host). Both files appear
/// whole or not at all.
#ifndef SIDCAR_RECORDER_H
#define SIDCAR_RECORDER_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scRecorder scRecorder;

/// Columns: every force element channel (deflection, rate, spring,
/// damping, total), every bushing's force on its second link in world axes,
/// and every moving body's COM position and acceleration.
/// Opens DIR/channels.csv (temporary until sc_recorder_finish).
scRecorder *sc_recorder_create(const scSim *sim, const char *dir,
                               scError *err);

/// sc_recorder_create keeping only the columns whose names match one of
/// `patterns` (comma-separated globs: `*` any run of characters, `?` any
/// one, everything else literal, so units in brackets match as written:
/// "mount_*.z_force[N],*.com_z[m]"); t[s] is always the first column.
/// NULL or "" keeps every column. A pattern that matches no column fails
/// ("option --channels: 'x*' matches no column ...").
scRecorder *sc_recorder_create_selected(const scSim *sim, const char *dir,
                                        const char *patterns, scError *err);

/// The file the channels go to: channels.csv ("%.9g", a header of the
/// names) or channels.h5 (HDF5, exact doubles: a group per element, a
/// dataset per channel with its units, summary.json's facts as attributes;
/// sidcar/hdf5_writer.h).
typedef enum scRecordFormat { SC_RECORD_CSV, SC_RECORD_HDF5 } scRecordFormat;

/// sc_recorder_create_selected writing `format`.
scRecorder *sc_recorder_create_format(const scSim *sim, const char *dir,
                                      const char *patterns,
                                      scRecordFormat format, scError *err);

/// sc_recorder_create_format for a run of `rows` rows at most, known in
/// advance (sc_run_rows): channels.h5's datasets are made at that length
/// (sc_h5_create_planned: less to write at the finish) and cut to the rows
/// recorded if the run stops early; a row past `rows` fails. rows <= 0:
/// unknown (sc_recorder_create_format). The CSV is the same either way.
scRecorder *sc_recorder_create_planned(const scSim *sim, const char *dir,
                                       const char *patterns,
                                       scRecordFormat format, long rows,
                                       scError *err);

/// "channels.csv" or "channels.h5".
const char *sc_recorder_file_name(scRecordFormat format);

/// Checks `patterns` as sc_recorder_create_selected does, without opening
/// anything: every pattern matches at least one of sim's columns (a run
/// checks this before its settle).
bool sc_recorder_check_patterns(const scSim *sim, const char *patterns,
                                scError *err);

/// True when `name` matches the glob `pattern` (`*`, `?`, literal
/// otherwise), the pattern ending at its first ',' or NUL.
bool sc_recorder_glob(const char *pattern, const char *name);

/// The columns a recorder of `sim` would write, in order (t[s] first):
/// fn(user, name) for each (fn NULL: count only); their number, or -1
/// ("out of memory" in err).
int sc_recorder_columns(const scSim *sim,
                        void (*fn)(void *user, const char *name), void *user,
                        scError *err);

/// Appends one row at the simulation's current time.
bool sc_recorder_row(scRecorder *r, scError *err);

/// Run facts for the summary. The wall times go into its `measured`
/// object: everything outside it is byte-identical between runs (and
/// machines) of one build.
typedef struct scRunFacts {
  const char *status;   ///< "ok", "diverged" or "interrupted"
  const char *message;  ///< the divergence message, or NULL
  double wall_s;        ///< wall time of the stepping [s]
  double settle_wall_s; ///< ... of the static equilibrium [s]
  double load_wall_s;   ///< ... of loading and building the model [s]
  // What the run was (computed: byte-identical between runs of one build).
  const char *tool_version;  ///< e.g. "0.1.0", or NULL
  const char *scenario_path; ///< the scenario file, or NULL
  int argc;                  ///< the command line (options as given)
  char *const *argv;
  double dt_s;               ///< time step [s]
  double duration_s;         ///< simulated time asked for [s]
  long record_every;         ///< a row every N steps
  bool settled;              ///< a static equilibrium was found first
  double settle_s;           ///< its simulated time [s]
  double settle_speed;       ///< the fastest body's speed at its end
  /// Attributes set over the model file's (--set), in the order given:
  /// summary.json's "overrides" object (left out when there are none).
  const scOverride *overrides;
  int noverrides;
} scRunFacts;

/// Writes summary.json (and, in channels.h5, its facts as attributes) and
/// puts both files in place.
bool sc_recorder_finish(scRecorder *r, const scRunFacts *facts, scError *err);

/// Frees the recorder; discards the files if not finished.
void sc_recorder_destroy(scRecorder *r);

#ifdef __cplusplus
}
#endif

#endif
