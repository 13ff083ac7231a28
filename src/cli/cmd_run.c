// sidcar run: load a model, find its static equilibrium, run it with the
// prescribed excitation, record channels.csv and summary.json.
#include <errno.h>
#include <signal.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <ode/ode.h>

#include "cli_model.h"
#include "commands.h"
#include "options.h"
#include "overrides.h"
#include "sidcar/excitation.h"
#include "sidcar/file_hash.h"
#include "sidcar/pose.h"
#include "sidcar/output_file.h"
#include "sidcar/recorder.h"
#include "sidcar/run.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/sim_kind.h"
#include "sidcar/sim_state.h"
#include "sidcar/table_file.h"
#ifdef SIDCAR_HAVE_RENDER
#include "run_frames.h"
#endif

typedef struct RunArgs {
  const char *file, *output, *package_path, *shake, *shake_file;
  const char *torque_link, *torque_axis, *scenario;
  double duration, dt, shake_freq, shake_amp, shake_sweep_to, shake_ramp;
  double torque_mean, torque_amp, torque_freq;
  double erp;
  long record_every;
  int stepper;
  int format; // scRecordFormat: 0 csv, 1 hdf5
  bool no_settle, ground, arrows, quiet;
  double slope, fps;
  double initial_speed; // [m/s], --initial-speed
  const char *frames, *video, *size, *follow;
  const char *channels; // --channels globs, or NULL: every column
  const char *save_state, *initial_state; // --save-state, --initial-state
  scOptList sets;       // --set NAME=VALUE
} RunArgs;

static const char *const kStepper[] = {"step", "quickstep", NULL};
static const char *const kFormat[] = {"csv", "hdf5", NULL}; // scRecordFormat

#define NUM(name, field, unit, def, help) \
  SC_OPT_NUM(name, &a->field, unit, def, help)
#define STR_AS(name, meta, field, def, help) \
  SC_OPT_STR_AS(name, meta, &a->field, def, help)
#define STR(name, field, def, help) \
  SC_OPT_STR(name, &a->field, def, help)

static void make_spec(RunArgs *a, scOption *opt, size_t cap,
                      scCommandSpec *spec, const char **positional) {
  scOption table[] = {
      STR("scenario", scenario, "none",
          "YAML time tables of inputs: drive.<joint> [m or rad], "
          "torque.<link>.x|y|z [N*m], force.<link>.x|y|z [N], offset.<sidcar:sid> [m or rad], "
          "crank_torque.<name> [N*m], clutch.<name>, brake, brake.<name>, "
          "gear, spin.<joint> [rad/s]; with a sidcar:engine starter, fuel, "
          "throttle, governor, fuel_cmd, dyno [N*m]; `sidcar check FILE` "
          "lists a model's with units and ranges (docs/scenarios.md)"),
      {"set", SC_OPT_LIST, &a->sets, "", "none", sc_cli_set_help, NULL,
       false, "NAME=VALUE"},
      NUM("duration", duration, "s", "the scenario's, else 1",
          "simulated time after t = 0"),
      NUM("dt", dt, "s", "the scenario's, else 1e-4", "time step"),
      NUM("erp", erp, "-", "ODE's, 0.2",
          "ODE's error reduction: the share of joint and loop drift "
          "corrected each step, 0..1 (docs/engine.md)"),
      STR_AS("output", "DIR", output, "out/<robot name>",
          "directory for channels.csv (or .h5) and summary.json (created)"),
      STR_AS("channels", "PATTERN,...", channels, "every column",
          "record only the columns matching these globs, comma-separated "
          "(`*` any run, `?` one character, the rest literal: "
          "'mount_*.z_force[N],*.com_z[m]'; `sidcar check FILE --channels` "
          "lists the names)"),
      {"format", SC_OPT_CHOICE, &a->format, "", "csv",
       "the channels' file: channels.csv (%.9g) or channels.h5 (HDF5, exact "
       "doubles, a group per element, units as attributes)", kFormat, false,
       NULL},
      {"record-every", SC_OPT_COUNT, &a->record_every, "steps", "10",
       "record one row every N steps", NULL, false, NULL},
      {"stepper", SC_OPT_CHOICE, &a->stepper, "", "step",
       "ODE stepper: dWorldStep (exact) or dWorldQuickStep", kStepper, false, NULL},
      {"quiet", SC_OPT_FLAG, &a->quiet, "", "off",
       "no progress lines on stderr (settle, then the run: simulated time, "
       "real-time factor, time left)", NULL, false, NULL},
      {"no-settle", SC_OPT_FLAG, &a->no_settle, "", "off",
       "start from the assembled pose instead of the static equilibrium",
       NULL, false, NULL},
      STR_AS("save-state", "FILE", save_state, "none",
          "write the state at t = 0 (after the settle, before the start "
          "spins) to FILE, for --initial-state (docs/run.md)"),
      STR_AS("initial-state", "FILE", initial_state, "none (settle)",
          "start from the state --save-state wrote instead of settling; "
          "refused unless made from the same model file, --set list, "
          "options and start inputs (docs/run.md)"),
      {"ground", SC_OPT_FLAG, &a->ground, "", "off",
       "a ground plane through the world origin (collision shapes touch it)",
       NULL, false, NULL},
      NUM("slope", slope, "%", "0",
          "road grade: the ground rises towards +x by this (tan(angle) * "
          "100; negative = descent); implies --ground"),
      NUM("initial-speed", initial_speed, "m/s", "the scenario's, else at "
          "rest", "start the vehicle rolling at this speed after the "
          "settle: wheels rolling, the driveline in gear at the matching "
          "speed (negative: backwards; docs/scenarios.md)"),
      STR_AS("frames", "DIR", frames, "none",
          "write animation frames DIR/frame_000000.png ... (needs the "
          "renderer)"),
      STR("video", video, "none",
          "also pipe the frames to ffmpeg into FILE.mp4 (needs ffmpeg)"),
      NUM("fps", fps, "1/s", "30", "frames per second of simulated time"),
      STR_AS("size", "WxH", size, "1280x720", "frame size WIDTHxHEIGHT [px]"),
      STR_AS("follow", "LINK", follow, "none (a still camera framing the model at "
          "t = 0)", "link the camera follows"),
      {"arrows", SC_OPT_FLAG, &a->arrows, "", "off",
       "draw the bushings' forces as arrows in the frames", NULL, false, NULL},
      STR_AS("package-path", "DIRS", package_path, "$ROS_PACKAGE_PATH",
          "directories for package:// URIs, colon-separated"),
      STR_AS("shake", "JOINT", shake, "the model's only sidcar:drive",
          "drive joint moved by the shaker"),
      NUM("shake-freq", shake_freq, "Hz", "no shaking",
          "shaker sine frequency (sweep start)"),
      NUM("shake-amp", shake_amp, "m or rad", "required with --shake-freq",
          "shaker amplitude"),
      NUM("shake-sweep-to", shake_sweep_to, "Hz", "no sweep",
          "sweep linearly to this frequency over --duration"),
      NUM("shake-ramp", shake_ramp, "s", "0",
          "shaker amplitude rises linearly over this time"),
      STR("shake-file", shake_file, "none",
          "shaker displacement history, columns t [s], position [m or rad]"),
      STR_AS("torque-link", "LINK", torque_link, "none",
          "link that gets an external torque (engine torque reaction)"),
      STR_AS("torque-axis", "X,Y,Z", torque_axis, "0,1,0",
          "torque axis in the link's frame, X,Y,Z (normalised)"),
      NUM("torque-mean", torque_mean, "N*m", "0", "mean torque"),
      NUM("torque-amp", torque_amp, "N*m", "0", "torque sine amplitude"),
      NUM("torque-freq", torque_freq, "Hz", "0", "torque sine frequency"),
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  (void)cap;
  memcpy(opt, table, sizeof table);
  spec->name = "run";
  spec->usage = "sidcar run FILE.urdf [options]";
  spec->summary =
      "Loads FILE.urdf, settles it to static equilibrium under gravity (SID\n"
      "states start there), runs it for --duration with the excitation given,\n"
      "and writes DIR/channels.csv (element.channel[unit] columns, time\n"
      "first; channels.h5 with --format hdf5) and DIR/summary.json (static,\n"
      "peak and RMS of every column; steps, wall time, real-time factor).\n"
      "Exit 1 if the run diverges (the rows recorded so far are kept), 2 on\n"
      "bad input.";
  spec->options = opt;
  spec->positional = positional;
  spec->max_positional = 1;
}

int sc_cmd_run_option(const char *name) {
  RunArgs a;
  memset(&a, 0, sizeof a);
  scOption options[SC_MAX_OPTIONS];
  scCommandSpec spec;
  const char *positional[1] = {NULL};
  make_spec(&a, options, sizeof options, &spec, positional);
  const scOption *o = sc_options_find(&spec, name);
  return !o ? -1 : o->kind == SC_OPT_FLAG ? 0 : 1;
}

static int fail(int code, const char *msg) {
  fprintf(stderr, "sidcar run: %s\n", msg);
  return code;
}

// A nonzero direction X,Y,Z, normalised.
static bool parse_axis(const char *text, double axis[3]) {
  scError ignored;
  if (!sc_parse_vec3(text, "torque-axis", axis, &ignored)) return false;
  double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(n > 0.0)) return false;
  for (int i = 0; i < 3; ++i) axis[i] /= n;
  return true;
}

// Creates dir (one level); fine if it exists.
static bool make_dir(const char *dir, scError *err) {
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return true;
    sc_error_set(err, "option --output: '%s' exists and is not a directory",
                 dir);
    return false;
  }
  if (mkdir(dir, 0777) != 0) {
    sc_error_set(err, "option --output: cannot create directory '%s': %s",
                 dir, strerror(errno));
    return false;
  }
  return true;
}

// The CLI's side of the run's inputs (sidcar/sim_inputs.h): a shaker
// table read from --shake-file is owned here.
typedef struct Excitation {
  scSimInputs *in;
  scTable shake_table;
  double *shake_t, *shake_v;
} Excitation;

static bool make_excitation(scCommandSpec *spec, const RunArgs *a,
                            scSim *sim, const scScenario *sc, Excitation *x,
                            scError *err) {
  const scModel *m = sc_sim_model(sim);
  memset(x, 0, sizeof *x);
  if (sc) {
    static const char *const excl[] = {"shake", "shake-freq", "shake-file",
                                       "torque-link"};
    for (size_t i = 0; i < sizeof excl / sizeof excl[0]; ++i) {
      if (sc_options_given(spec, excl[i])) {
        sc_error_set(err, "option --%s cannot be used with --scenario (put "
                          "the input in the scenario)", excl[i]);
        return false;
      }
    }
    x->in = sc_sim_inputs_create(sim, sc, err);
    return x->in != NULL;
  }
  x->in = sc_sim_inputs_create(sim, NULL, err);
  if (!x->in) return false;
  int drive = -1;
  scSignal shake;
  memset(&shake, 0, sizeof shake);
  bool shaking = sc_options_given(spec, "shake-freq") || a->shake_file;
  if (sc_options_given(spec, "shake-freq") && a->shake_file) {
    sc_error_set(err, "options --shake-freq and --shake-file exclude each "
                      "other");
    return false;
  }
  if (!shaking && (sc_options_given(spec, "shake-amp") || sc_options_given(spec, "shake-sweep-to") ||
                   sc_options_given(spec, "shake-ramp"))) {
    sc_error_set(err, "shaker options need --shake-freq or --shake-file");
    return false;
  }
  if (shaking || a->shake) {
    if (a->shake) {
      for (int i = 0; i < m->ndrive; ++i)
        if (strcmp(m->joint[m->drive[i].joint].name, a->shake) == 0 ||
            strcmp(m->drive[i].name, a->shake) == 0)
          drive = i;
      if (drive < 0) {
        sc_error_set(err, "option --shake: '%s' is not a sidcar:drive joint "
                          "of %s", a->shake, m->path);
        return false;
      }
    } else if (m->ndrive == 1) {
      drive = 0;
    } else {
      sc_error_set(err, "option --shake: %s has %d drives; name one",
                   m->path, m->ndrive);
      return false;
    }
  }
  if (sc_options_given(spec, "shake-freq")) {
    if (!(a->shake_freq > 0.0) || !sc_options_given(spec, "shake-amp")) {
      sc_error_set(err, sc_options_given(spec, "shake-amp")
                            ? "option --shake-freq must be > 0"
                            : "option --shake-amp is required with "
                              "--shake-freq");
      return false;
    }
    if (sc_options_given(spec, "shake-sweep-to") && !(a->shake_sweep_to > 0.0)) {
      sc_error_set(err, "option --shake-sweep-to must be > 0");
      return false;
    }
    if (a->shake_ramp < 0.0) {
      sc_error_set(err, "option --shake-ramp must be >= 0");
      return false;
    }
    shake.kind = sc_options_given(spec, "shake-sweep-to") ? SC_SIGNAL_SWEEP
                                                : SC_SIGNAL_SINE;
    shake.amp = a->shake_amp;
    shake.f0_hz = a->shake_freq;
    shake.f1_hz = a->shake_sweep_to;
    shake.sweep_s = a->duration;
    shake.ramp_s = a->shake_ramp;
  } else if (a->shake_file) {
    static const char *const names[] = {"t", "position"};
    if (!sc_table_read(a->shake_file, 2, names, true, 2, &x->shake_table, err))
      return false;
    size_t n = x->shake_table.rows;
    x->shake_t = malloc(n * sizeof(double));
    x->shake_v = malloc(n * sizeof(double));
    if (!x->shake_t || !x->shake_v) {
      sc_error_set(err, "out of memory");
      return false;
    }
    sc_table_column(&x->shake_table, 0, x->shake_t);
    sc_table_column(&x->shake_table, 1, x->shake_v);
    shake.kind = SC_SIGNAL_TABLE;
    shake.t = x->shake_t;
    shake.v = x->shake_v;
    shake.n = n;
  }
  if (drive >= 0) sc_sim_inputs_set_shaker(x->in, drive, &shake);
  bool torque_opts = sc_options_given(spec, "torque-axis") || sc_options_given(spec, "torque-mean") ||
                     sc_options_given(spec, "torque-amp") || sc_options_given(spec, "torque-freq");
  if (torque_opts && !a->torque_link) {
    sc_error_set(err, "torque options need --torque-link");
    return false;
  }
  if (a->torque_link) {
    int link = sc_model_link_index(m, a->torque_link);
    double axis_v[3];
    scSignal torque;
    memset(&torque, 0, sizeof torque);
    if (link < 0) {
      sc_error_set(err, "option --torque-link: no link '%s' in %s",
                   a->torque_link, m->path);
      return false;
    }
    const char *axis = a->torque_axis ? a->torque_axis : "0,1,0";
    if (!parse_axis(axis, axis_v)) {
      sc_error_set(err, "option --torque-axis: '%s' is not a nonzero vector "
                        "X,Y,Z", axis);
      return false;
    }
    if (sc_options_given(spec, "torque-amp") && !(a->torque_freq > 0.0)) {
      sc_error_set(err, "option --torque-freq must be > 0 with --torque-amp");
      return false;
    }
    torque.kind = sc_options_given(spec, "torque-amp") ? SC_SIGNAL_SINE
                                            : SC_SIGNAL_CONSTANT;
    torque.mean = a->torque_mean;
    torque.amp = a->torque_amp;
    torque.f0_hz = a->torque_freq;
    sc_sim_inputs_set_link_torque(x->in, link, axis_v, &torque);
  }
  return true;
}

static void free_excitation(Excitation *x) {
  sc_sim_inputs_free(x->in);
  sc_table_free(&x->shake_table);
  free(x->shake_t);
  free(x->shake_v);
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// What the run's callbacks write: the recorder, made at the first row
// (t = 0, after the settle), and the frames, made before the settle (they
// take the still camera's and the arrows' measure at their first frame).
typedef struct RunOutput {
  const char *dir;
  const char *channels; // --channels, or NULL
  scRecordFormat format; // --format
  const scRunOptions *run; // its duration and rows' spacing (the plan)
  scRecorder *rec;
  const struct Progress *progress; // NULL: --quiet
  const char *save_state;          // --save-state FILE, or NULL
  const scSimStateKey *state_key;  // what the state is made from
  bool state_settled;              // the state at t = 0 is settled
#ifdef SIDCAR_HAVE_RENDER
  scRunFrames *frames; // made before the settle
#endif
} RunOutput;

static void on_progress(void *user, const struct scRunProgress *p);

static void on_run_progress(void *user, const scRunProgress *p) {
  const RunOutput *o = user;
  on_progress((void *)o->progress, p);
}

static bool on_row(void *user, const scSim *s, scError *err) {
  RunOutput *o = user;
  // Made at the first row, for the rows of the whole run at the sim's dt.
  if (!o->rec &&
      !(o->rec = sc_recorder_create_planned(
            s, o->dir, o->channels, o->format,
            sc_run_rows(o->run, sc_sim_options(s)->dt), err)))
    return false;
  return sc_recorder_row(o->rec, err);
}

// After the settle: --save-state.
static bool on_settled(void *user, scSim *s, scError *err) {
  RunOutput *o = user;
  return sc_sim_state_write(s, o->state_key, o->state_settled, o->save_state,
                           "save-state", err);
}

// What a state of this run is made from: the model file's bytes (their
// hash in hash) and the --set list as "NAME=VALUE" lines (in text).
static bool state_key(const RunArgs *a, const scCliOverrides *sets,
                      char hash[17], char *text, size_t size,
                      scSimStateKey *key, scError *err) {
  memset(key, 0, sizeof *key);
  key->tool_version = SIDCAR_VERSION;
  key->model_path = a->file;
  key->overrides = text;
  text[0] = '\0';
  for (int i = 0, at = 0; i < sets->n; ++i) {
    int n = snprintf(text + at, size - (size_t)at, "%s=%s\n",
                     sets->ov[i].name, sets->ov[i].value);
    if (n < 0 || (size_t)(at + n) >= size) {
      sc_error_set(err, "option --set: the list is too long for a state");
      return false;
    }
    at += n;
  }
  sc_file_hash(a->file, hash);
  key->model_hash = hash;
  if (hash[0]) return true;
  sc_error_set(err, "option --%s: cannot read the model file '%s' again "
                    "for its hash", a->initial_state ? "initial-state"
                                                     : "save-state", a->file);
  return false;
}

#ifdef SIDCAR_HAVE_RENDER
static bool on_step(void *user, const scSim *s, scError *err) {
  RunOutput *o = user;
  return sc_run_frames_step(o->frames, s, err);
}
#endif

// Progress on stderr: on a terminal one line rewritten in place (4 a
// second), else a line every 2 s (CI logs), and each phase's last.
typedef struct Progress {
  bool tty;
} Progress;

static void on_progress(void *user, const scRunProgress *p) {
  const Progress *pr = user;
  char line[200];
  if (p->settling) {
    snprintf(line, sizeof line, "settle: %.2f s simulated, fastest body "
             "%.2g m/s%s", p->sim_s, p->speed, p->done ? ", done" : "");
  } else {
    double rtf = p->wall_s > 0.0 ? p->sim_s / p->wall_s : 0.0;
    double left = rtf > 0.0 ? fmax(0.0, p->total_s - p->sim_s) / rtf : 0.0;
    snprintf(line, sizeof line, "run: %.3g / %.3g s (%.0f %%), real-time "
             "factor %.3g, %.0f s left", p->sim_s, p->total_s,
             p->total_s > 0 ? 100.0 * p->sim_s / p->total_s : 0.0, rtf, left);
  }
  if (pr->tty)
    fprintf(stderr, "\r\033[Ksidcar run: %s%s", line, p->done ? "\n" : "");
  else
    fprintf(stderr, "sidcar run: %s\n", line);
  fflush(stderr);
}

static int run_model(scCommandSpec *spec, RunArgs *a, const scScenario *scen,
                     double t_start, int argc, char **argv);

// ODE's error and debug handlers (process-global, so the CLI's, not the
// library's): ODE calls them on an internal fault (a non-finite quaternion
// from a diverged state) and they must not return into it. The checks
// before each step are meant to stop a run first; should one get through,
// the rows recorded so far are written with status "diverged" and the
// program exits 1 from here.
// SIGINT / SIGTERM: the handler only records the signal; sc_run stops
// after the current step (its cancel flag) and the rows so far are written
// whole, status "interrupted"; exit 128 + the signal.
static volatile sig_atomic_t cancel_signal;

static void on_signal(int sig) { cancel_signal = sig; }

// dir/name, when it is a regular file of an earlier run.
static void remove_regular(const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  struct stat st;
  if (lstat(path, &st) == 0 && S_ISREG(st.st_mode)) unlink(path);
}

// The results of an earlier run in dir, when this one recorded nothing.
static void remove_stale(const char *dir) {
  static const char *const names[] = {"channels.csv", "channels.h5",
                                      "summary.json"};
  for (int i = 0; i < 3; ++i) remove_regular(dir, names[i]);
}

static RunOutput *g_run_output;
static const scSim *g_run_sim;

static void ode_fault(int num, const char *msg, va_list ap) {
  char text[512];
  vsnprintf(text, sizeof text, msg, ap);
  char why[700];
  snprintf(why, sizeof why, "t = %.6g s: ODE internal error %d: %s (the run "
           "diverged)", g_run_sim ? sc_sim_time(g_run_sim) : 0.0, num, text);
  fflush(stdout);
  RunOutput *o = g_run_output;
  scError err = {{0}};
  if (o && o->rec) {
    scRunFacts facts = {.status = "diverged", .message = why,
                        .tool_version = SIDCAR_VERSION};
    if (sc_recorder_finish(o->rec, &facts, &err))
      fprintf(stderr, "sidcar run: %s (rows up to then kept in %s/%s)\n",
              why, o->dir, sc_recorder_file_name(o->format));
    else
      fprintf(stderr, "sidcar run: %s; %s\n", why, err.message);
    sc_recorder_destroy(o->rec);
    o->rec = NULL;
  } else {
    fprintf(stderr, "sidcar run: %s\n", why);
  }
  exit(SC_EXIT_FAILED);
}

static void ode_message(int num, const char *msg, va_list ap) {
  char text[512];
  vsnprintf(text, sizeof text, msg, ap);
  fprintf(stderr, "sidcar run: warning: ODE message %d: %s\n", num, text);
}

int sc_cmd_run(int argc, char **argv) {
  double t_start = now_s();
  // From the start: a signal while the model loads stops the run at once.
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  RunArgs a;
  memset(&a, 0, sizeof a);
  a.record_every = 10;
  a.fps = 30.0;
  scOption options[SC_MAX_OPTIONS];
  scCommandSpec spec;
  const char *positional[1] = {NULL};
  make_spec(&a, options, sizeof options, &spec, positional);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scError err = {{0}};
  if (spec.positional_count != 1)
    return fail(SC_EXIT_USAGE, "give one FILE.urdf (see sidcar run --help)");
  a.file = positional[0];
  scScenario *scen = NULL;
  if (a.scenario) {
    scen = sc_scenario_load(a.scenario, &err);
    if (!scen) return fail(SC_EXIT_USAGE, err.message);
  }
  int rc = run_model(&spec, &a, scen, t_start, argc, argv);
  sc_scenario_free(scen);
  return rc;
}

static int run_model(scCommandSpec *specp, RunArgs *ap, const scScenario *scen,
                     double t_start, int argc, char **argv) {
  scCommandSpec spec = *specp;
  RunArgs a = *ap;
  scError err = {{0}};
  // The scenario's values, then the options given (sidcar/run.h).
  scSimOptions so = sc_sim_default_options();
  scRunOptions ro;
  sc_run_defaults(scen, &so, &ro);
  bool dur_opt = sc_options_given(&spec, "duration");
  bool dt_opt = sc_options_given(&spec, "dt");
  if (!dur_opt) a.duration = ro.duration_s;
  if (!dt_opt) a.dt = so.dt;
  // A dt or duration the scenario gave is reported at its line (issue 15).
  int dt_line = !dt_opt && scen ? scen->dt_line : 0;
  int dur_line = !dur_opt && scen ? scen->duration_line : 0;
  char msg[4400];
  if (!(a.duration > 0.0))
    return fail(SC_EXIT_USAGE, "option --duration must be > 0");
  if (!(a.dt > 0.0) || a.dt > a.duration) {
    if (a.dt > 0.0 && dt_line)
      snprintf(msg, sizeof msg, "%s:%d: dt = %g s is longer than the run's "
               "duration %g s%s", scen->path, dt_line, a.dt, a.duration,
               dur_opt ? " (--duration)" : "");
    else if (a.dt > 0.0 && dur_line)
      snprintf(msg, sizeof msg, "option --dt: %g s is longer than the "
               "scenario's duration (%s:%d: %g s)", a.dt, scen->path,
               dur_line, a.duration);
    else
      snprintf(msg, sizeof msg, "option --dt must be > 0 and at most "
               "--duration");
    return fail(SC_EXIT_USAGE, msg);
  }
  if (!(a.fps > 0.0) || a.fps > 1000.0)
    return fail(SC_EXIT_USAGE, "option --fps must be > 0 and at most 1000");
#ifndef SIDCAR_HAVE_RENDER
  if (a.frames || a.video)
    return fail(SC_EXIT_USAGE, "options --frames and --video need the "
                               "renderer, which this sidcar was built "
                               "without (libosmesa6-dev, libpng-dev)");
#endif
  if (a.record_every < 1)
    return fail(SC_EXIT_USAGE, "option --record-every must be >= 1");
  // --size is checked whether or not frames are asked (like --fps): a bad
  // value is a mistake even where it has no effect.
  int frame_w = 1280, frame_h = 720;
  if (a.size && !sc_parse_size(a.size, &frame_w, &frame_h, &err))
    return fail(SC_EXIT_USAGE, err.message);
  if (a.duration / a.dt > 1e9) {
    if (dt_line)
      snprintf(msg, sizeof msg, "%s:%d: dt = %g s gives more than 1e9 steps "
               "in %g s%s", scen->path, dt_line, a.dt, a.duration,
               dur_opt ? " (--duration)" : "");
    else if (dur_line)
      snprintf(msg, sizeof msg, "%s:%d: duration = %g s gives more than 1e9 "
               "steps of %g s%s", scen->path, dur_line, a.duration, a.dt,
               dt_opt ? " (--dt)" : "");
    else
      snprintf(msg, sizeof msg, "options --duration / --dt give more than "
               "1e9 steps");
    return fail(SC_EXIT_USAGE, msg);
  }
  ro.duration_s = a.duration;
  ro.record_every = a.record_every;
  ro.settle = !a.no_settle;
  so.dt = a.dt;
  so.quickstep = (a.stepper == 1);
  if (sc_options_given(&spec, "erp")) {
    if (!(a.erp > 0.0 && a.erp <= 1.0)) {
      fprintf(stderr, "sidcar run: option --erp must be in (0, 1] (got %g)\n",
              a.erp);
      return SC_EXIT_USAGE;
    }
    so.erp = a.erp;
  }
  // The road: --slope, else the scenario's slope, else flat (if --ground).
  if (sc_options_given(&spec, "slope")) {
    if (!(fabs(a.slope) <= 100.0)) {
      fprintf(stderr, "sidcar run: option --slope must be within -100..100 "
                      "%% (got %g)\n", a.slope);
      return SC_EXIT_USAGE;
    }
    so.ground = true;
    so.slope_rad = atan(a.slope / 100.0);
  }
  if (a.ground) so.ground = true;
  if (a.initial_state && a.no_settle)
    return fail(SC_EXIT_USAGE, "options --initial-state and --no-settle "
                               "exclude each other (the state says whether "
                               "it settled)");
  sc_run_couple(&so, &ro);

  scCliOverrides sets;
  if (!sc_cli_overrides(&a.sets, &sets, &err))
    return fail(SC_EXIT_USAGE, err.message);
  scModel *m = sc_cli_load_model_set(&spec, a.package_path, sets.ov, sets.n);
  if (!m) return SC_EXIT_USAGE;
  for (int i = 0; i < m->ndiag; ++i)
    fprintf(stderr, "warning: %s\n", m->diag[i].message);
  int rc = SC_EXIT_USAGE;
  Excitation ex;
  memset(&ex, 0, sizeof ex);
  scSim *sim = NULL;
  RunOutput out;
  memset(&out, 0, sizeof out);
  char dir[4096];
  bool made_dir = false, made_frames = false;
  if (a.output) snprintf(dir, sizeof dir, "%s", a.output);
  else snprintf(dir, sizeof dir, "out/%s", m->name ? m->name : "run");
  out.dir = dir;
  scRunResult res;
  memset(&res, 0, sizeof res);
  if (sc_model_blocks_run(m, &err)) goto done;
  dSetErrorHandler(ode_fault);
  dSetDebugHandler(ode_fault);
  dSetMessageHandler(ode_message);
  sim = sc_sim_create(m, &so, &err);
  if (!sim || !make_excitation(&spec, &a, sim, scen, &ex, &err)) goto done;
  // The initial speed: --initial-speed, else the scenario's; refused now,
  // before the settle, where the model cannot roll.
  if (sc_options_given(&spec, "initial-speed")) {
    if (!(fabs(a.initial_speed) <= SC_MAX_INITIAL_SPEED)) {
      sc_error_set(&err, "option --initial-speed must be within -100..100 "
                         "m/s (got %g)", a.initial_speed);
      goto done;
    }
    ro.roll = true;
    ro.roll_speed = a.initial_speed;
  }
  if (ro.roll && !sc_sim_roll_check(sim, &err)) {
    char where[4200];
    if (sc_options_given(&spec, "initial-speed"))
      snprintf(where, sizeof where, "option --initial-speed");
    else
      snprintf(where, sizeof where, "%s:%d: initial_speed", scen->path,
               scen->initial_speed_line);
    sc_error_prefix(&err, where);
    goto done;
  }
  out.channels = a.channels;
  out.format = a.format == 1 ? SC_RECORD_HDF5 : SC_RECORD_CSV;
  out.run = &ro;
  const char *channels_file = sc_recorder_file_name(out.format);
  if (!sc_recorder_check_patterns(sim, a.channels, &err)) goto done;
  // The saved state (sidcar/sim_state.h): refused before any folder is
  // made; loaded with the inputs at their t = 0 values, as a settle starts.
  scSimStateKey key;
  char key_text[SC_MAX_REPEATS * 300], key_hash[17];
  bool state_settled = ro.settle;
  double load_state_s = 0.0;
  if ((a.save_state || a.initial_state) &&
      !state_key(&a, &sets, key_hash, key_text, sizeof key_text, &key, &err))
    goto done;
  if (a.save_state && !sc_output_check(a.save_state, "save-state", &err))
    goto done;
  if (a.initial_state) {
    double t0 = now_s();
    sc_sim_inputs_apply(ex.in, sim, 0.0);
    if (!sc_sim_state_read(sim, &key, a.initial_state, "initial-state",
                           &state_settled, &err))
      goto done;
    ro.from_state = true;
    load_state_s = now_s() - t0;
  }
  if (a.save_state) {
    out.save_state = a.save_state;
    out.state_key = &key;
    out.state_settled = state_settled;
    ro.settled = on_settled;
  }
  // Folders this run makes are taken away again if it stops on bad input
  // before running (rmdir: only empty ones), so exit 2 leaves nothing.
  struct stat st_before;
  made_dir = stat(dir, &st_before) != 0;
  made_frames = a.frames && stat(a.frames, &st_before) != 0;
  if (!a.output) make_dir("out", &err);
  if (!make_dir(dir, &err)) goto done;
  // The run's files are written whole at the end: a special file where
  // one goes is refused now, before the settle (sidcar/output_file.h).
  {
    char file[4200];
    snprintf(file, sizeof file, "%s/%s", dir, channels_file);
    if (!sc_output_check(file, "output", &err)) goto done;
    snprintf(file, sizeof file, "%s/summary.json", dir);
    if (!sc_output_check(file, "output", &err)) goto done;
  }
#ifdef SIDCAR_HAVE_RENDER
  if (a.frames || a.video) {
    scRunFramesDef fd = {a.frames, a.video, a.fps, frame_w, frame_h,
                         a.follow, a.arrows, so.ground, so.slope_rad};
    ro.step = on_step;
    // Made now, before the settle: a bad --frames, --video or --follow is
    // exit 2 at once (the still camera and the arrows take their measure
    // at the first frame, t = 0).
    if (!(out.frames = sc_run_frames_create(&fd, sim, &err))) goto done;
  }
#endif
  double load_wall_s = now_s() - t_start;
  rc = SC_EXIT_FAILED;
  ro.inputs = ex.in;
  ro.user = &out;
  ro.row = on_row;
  Progress progress = {isatty(STDERR_FILENO) == 1};
  if (!a.quiet) {
    out.progress = &progress;
    ro.progress = on_run_progress;
    ro.progress_every_s = progress.tty ? 0.25 : 2.0;
  }
  g_run_output = &out;
  g_run_sim = sim;
  ro.cancel = &cancel_signal;
  bool ran = sc_run(sim, &ro, &res);
  g_run_output = NULL;
  g_run_sim = NULL;
  bool interrupted = res.status == SC_RUN_INTERRUPTED;
  if (interrupted) rc = 128 + (int)cancel_signal;
  if (!ran && (!out.rec || (res.status != SC_RUN_DIVERGED && !interrupted))) {
    // Nothing of this run was recorded: an older result in the folder must
    // not look like this run's.
    remove_stale(dir);
    err = res.error;
    if (interrupted)
      sc_error_set(&err, "%s by %s: nothing recorded (an earlier result in "
                   "%s was removed)", res.error.message,
                   cancel_signal == SIGINT ? "SIGINT" : "SIGTERM", dir);
    goto done;
  }
  bool diverged = !ran && !interrupted;
  if (a.initial_state) { // the settle's facts are the state's
    res.settle_wall_s = load_state_s;
    sc_sim_settle_result(sim, &res.settle_s, &res.settle_speed);
  }
#ifdef SIDCAR_HAVE_RENDER
  long nframes = sc_run_frames_count(out.frames);
  bool frames_ok = sc_run_frames_close(out.frames, &err);
  out.frames = NULL;
  if (!frames_ok) goto done;
  if (nframes > 0)
    printf("sidcar run: %ld frames in %s%s%s\n", nframes,
           a.frames ? a.frames : "", a.frames && a.video ? " and " : "",
           a.video ? a.video : "");
#endif
  scRunFacts facts = {diverged ? "diverged" : interrupted ? "interrupted"
                                                       : "ok",
                      ran ? NULL : res.error.message, res.run_wall_s,
                      res.settle_wall_s, load_wall_s, SIDCAR_VERSION,
                      a.scenario, argc, argv, a.dt, a.duration,
                      a.record_every, state_settled, res.settle_s,
                      res.settle_speed, sets.ov, sets.n};
  if (!sc_recorder_finish(out.rec, &facts, &err)) goto done;
  // An earlier run's channels in the other format are not this run's.
  remove_regular(dir, sc_recorder_file_name(out.format == SC_RECORD_HDF5
                                                ? SC_RECORD_CSV
                                                : SC_RECORD_HDF5));
  if (interrupted) {
    sc_error_set(&err, "%s by %s (rows up to then kept in %s/%s, "
                 "summary.json status interrupted)", res.error.message,
                 cancel_signal == SIGINT ? "SIGINT" : "SIGTERM", dir,
                 channels_file);
    goto done;
  }
  if (diverged) {
    sc_error_set(&err, "%s (rows up to then kept in %s/%s)",
                 res.error.message, dir, channels_file);
    goto done;
  }
  printf("sidcar run: %s: %ld steps of %g s, %.3g s simulated in %.3g s "
         "(real-time factor %.3g)\n  %s/%s\n  %s/summary.json\n",
         a.file, sc_sim_steps(sim), a.dt, sc_sim_time(sim), facts.wall_s,
         facts.wall_s > 0 ? sc_sim_time(sim) / facts.wall_s : 0.0, dir,
         channels_file, dir);
  rc = SC_EXIT_OK;

done:
  if (rc != SC_EXIT_OK) fprintf(stderr, "sidcar run: %s\n", err.message);
#ifdef SIDCAR_HAVE_RENDER
  sc_run_frames_close(out.frames, NULL);
#endif
  if (rc == SC_EXIT_USAGE) {
    if (made_frames) rmdir(a.frames);
    if (made_dir) rmdir(dir);
  }
  sc_recorder_destroy(out.rec);
  sc_sim_destroy(sim);
  free_excitation(&ex);
  sc_model_free(m);
  return rc;
}
