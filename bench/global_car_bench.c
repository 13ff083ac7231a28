// The real-time factor of vehicles/startup_flat.yaml on
// vehicles/global_car.urdf at its dt (1e-4 s), on one core, as `sidcar run
// --record-every 20` runs it (scenario inputs, sc_sim_step, a recorder row
// every 20 steps into a temporary folder), and where the time goes:
// collision, force elements, ODE's step, the reads after it, recording,
// the rest (inputs, divergence check, probes). The static settle before
// t = 0 is timed on its own. Baseline, from the same run: the same model
// with every SID channel (joint sidcar:sid, bushing channels, half-shafts)
// a linear spring-damper, SC_SID_VISCOUS (f = spl(x) + c v, c = k_s(0)
// tg(phi) / (2 pi 10 Hz)). Best of `repeats` (each figure its own best:
// a burst of load on this shared machine hits one column of one run), the
// cases round robin; the force elements also timed alone at the end state.
// Also counts the bodies, joints, constraint rows and islands that
// dWorldStep solves, and times issue 13's baselines in the same run
// (baselines.h): ODE's dWorldStep on a 30-hinge chain and MuJoCo's mj_step
// on the same 30 bodies as a hinge tree (when the build has MuJoCo). Then
// the CLI's job as a user runs it (cli_job.h): the built `sidcar` spawned
// on the car with the scenario, with and without frames, its process wall
// and the load, settle and run walls of its summary.json. Last, issue
// 13's goals as the ratios of this run. Each row is
// recorded twice, timed apart: channels.csv (the table's `record`; `total`
// is the run as `sidcar run` makes it, with the CSV) and channels.h5
// (`--format hdf5`), then both finished (summary.json, the files in
// place): the cost of each as a share of the step and the files' sizes,
// issue 13's recording goal (recording_timing.h). Recorded in
// docs/benchmarks.md.
// Usage: global_car_bench [repeats [duration_s [sid|linear]]]
//   (defaults 3, the scenario's duration, both cases; one case only is
//   for profiling it, perf record ..., and runs no CLI job; a short
//   duration is a smoke run of everything, the CLI jobs included)
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ode/ode.h>

#include "sidcar/recorder.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/run.h"
#include "sidcar/sim_kind.h"

#include "baselines.h"
#include "cli_job.h"
#include "recording_timing.h"

// The ODE body of model body b (0 for the world's).
static dBodyID ode_body(const scSim *s, int b) {
  return sc_sim_link_body(s, sc_sim_model(s)->body[b].root_link);
}

enum { kRecordEvery = 20 };

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct Result {
  double settle;     // wall time of sc_sim_settle [s]
  double settle_sim; // simulated time it relaxed [s]
  double settle_speed; // the fastest body at its end [m/s or rad/s]
  double settle_force; // its force residual (net force / weight) [-]
  double total;      // wall time of the run after t = 0 [s]
  scSimProfile p;    // inside the steps (and the rows)
  double record;     // sc_recorder_row into channels.csv [s]
  double record_h5;  // ... into channels.h5 [s]
  double finish_csv; // sc_recorder_finish of each [s]
  double finish_h5;
  double bytes_csv;  // the files' sizes at the end [bytes]
  double bytes_h5;
  long rows;         // rows recorded
  int columns;       // columns a row
  double sim_s;      // simulated time [s]
  long steps;        // steps after t = 0
  double frozen;     // one force registry apply at the end state [s]
  double other;      // the rest of the run (set by keep_min) [s]
  double end_rpm;    // engine speed at the end [rpm], a sanity check
  double end_kmh;    // vehicle speed at the end [km/h]
} Result;

// Every SID channel of the model becomes a linear spring-damper.
static void make_viscous(scModel *m) {
  for (int i = 0; i < m->nsid; ++i) m->sid[i].params.scheme = SC_SID_VISCOUS;
  for (int i = 0; i < m->nbushing; ++i)
    for (int c = 0; c < 6; ++c)
      m->bushing[i].channel[c].scheme = SC_SID_VISCOUS;
  for (int i = 0; i < m->nshaft; ++i) m->shaft[i].params.scheme = SC_SID_VISCOUS;
}

// The first probe whose column name ends with `suffix`.
static double probe(const scSim *s, const char *suffix) {
  size_t ns = strlen(suffix);
  for (int i = 0; i < sc_sim_probe_count(s); ++i) {
    const char *n = sc_sim_probe_name(s, i);
    size_t nn = strlen(n);
    if (nn >= ns && strcmp(n + nn - ns, suffix) == 0)
      return *sc_sim_probe_source(s, i);
  }
  return NAN;
}

// ---------------------------------------------------------------- islands
// What dWorldStep solves now: the moving bodies joined by enabled joints
// into islands, and each island's constraint rows (ODE's counts a joint
// type: hinge and slider 5, ball 3, fixed 6, transmission 1, contact 3,
// an angular motor one a powered axis, +1 a powered hinge or slider; the
// limit rows, only at a stop, are left out).
typedef struct Census {
  int bodies, joints, rows, islands;
  struct { int bodies, joints, rows; const char *link; } island[32];
  int by_type[32];
} Census;

static int find(int *parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

static int joint_rows(dJointID j) {
  switch (dJointGetType(j)) {
  case dJointTypeHinge:
    return 5 + (dJointGetHingeParam(j, dParamFMax) > 0.0);
  case dJointTypeSlider:
    return 5 + (dJointGetSliderParam(j, dParamFMax) > 0.0);
  case dJointTypeBall: return 3;
  case dJointTypeFixed: return 6;
  case dJointTypeTransmission: return 1;
  case dJointTypeContact: return 3;
  case dJointTypeAMotor: {
    int n = 0;
    static const int fmax[3] = {dParamFMax1, dParamFMax2, dParamFMax3};
    for (int a = 0; a < dJointGetAMotorNumAxes(j); ++a)
      n += dJointGetAMotorParam(j, fmax[a]) > 0.0;
    return n;
  }
  default: return 0;
  }
}

static void census(const scSim *s, Census *c) {
  memset(c, 0, sizeof *c);
  int nb = sc_sim_model(s)->nbody;
  int *parent = malloc((size_t)nb * sizeof *parent);
  int *rows = calloc((size_t)nb, sizeof *rows);
  int *nbody = calloc((size_t)nb, sizeof *nbody);
  int *njoint = calloc((size_t)nb, sizeof *njoint);
  dJointID *seen = calloc(4096, sizeof *seen);
  int nseen = 0;
  for (int b = 0; b < nb; ++b) parent[b] = b;
  for (int b = 0; b < nb; ++b) {
    dBodyID id = ode_body(s, b);
    if (!id || dBodyIsKinematic(id)) continue;
    c->bodies++;
    for (int k = 0; k < dBodyGetNumJoints(id); ++k) {
      dJointID j = dBodyGetJoint(id, k);
      if (!dJointIsEnabled(j)) continue;
      bool dup = false;
      for (int q = 0; q < nseen && !dup; ++q) dup = seen[q] == j;
      if (dup || nseen == 4096) continue;
      seen[nseen++] = j;
    }
  }
  for (int q = 0; q < nseen; ++q) {
    dJointID j = seen[q];
    int b1 = -1, b2 = -1;
    for (int b = 0; b < nb; ++b) {
      if (!ode_body(s, b) || dBodyIsKinematic(ode_body(s, b))) continue;
      if (ode_body(s, b) == dJointGetBody(j, 0)) b1 = b;
      if (ode_body(s, b) == dJointGetBody(j, 1)) b2 = b;
    }
    if (b1 >= 0 && b2 >= 0) parent[find(parent, b1)] = find(parent, b2);
  }
  for (int q = 0; q < nseen; ++q) {
    dJointID j = seen[q];
    int b = -1;
    for (int k = 0; k < nb && b < 0; ++k)
      if (ode_body(s, k) && !dBodyIsKinematic(ode_body(s, k)) &&
          (ode_body(s, k) == dJointGetBody(j, 0) ||
           ode_body(s, k) == dJointGetBody(j, 1)))
        b = k;
    int r = joint_rows(j);
    c->joints++;
    c->rows += r;
    c->by_type[dJointGetType(j) & 31]++;
    rows[find(parent, b)] += r;
    njoint[find(parent, b)]++;
  }
  for (int b = 0; b < nb; ++b) {
    if (!ode_body(s, b) || dBodyIsKinematic(ode_body(s, b))) continue;
    nbody[find(parent, b)]++;
  }
  for (int b = 0; b < nb && c->islands < 32; ++b) {
    if (nbody[b] == 0) continue;
    int k = c->islands++;
    c->island[k].rows = rows[b];
    c->island[k].bodies = nbody[b];
    c->island[k].joints = njoint[b];
    c->island[k].link = sc_sim_model(s)->link[sc_sim_model(s)->body[b].root_link].name;
  }
  free(parent);
  free(rows);
  free(nbody);
  free(njoint);
  free(seen);
}

// ---------------------------------------------------------------- one run
static int run(const scModel *m, const scScenario *sc, double duration,
               Result *res, Census *cen) {
  scError err = {{0}};
  memset(res, 0, sizeof *res);
  int rc = 1;
  scSimOptions o;
  scRunOptions ro;
  bench_run_options(sc, duration, kRecordEvery, &o, &ro);
  BenchRecording rows;
  if (!bench_recording_open(&rows, "global_car_bench", now, &ro))
    return 1;
  scSim *s = sc_sim_create(m, &o, &err);
  scSimInputs *in = s ? sc_sim_inputs_create(s, sc, &err) : NULL;
  if (!in) goto done;
  ro.inputs = in;
  sc_sim_set_profile(s, &res->p);
  scRunResult rr;
  if (!sc_run(s, &ro, &rr)) {
    err = rr.error;
    goto done;
  }
  sc_sim_set_profile(s, NULL);
  res->settle = rr.settle_wall_s;
  sc_sim_settle_result(s, &res->settle_sim, &res->settle_speed);
  res->settle_force = sc_sim_settle_force_residual(s);
  // The run as `sidcar run` makes it (the CSV's rows, not the HDF5's);
  // each recorder's creation, at its first row, counted in its rows.
  res->record = rows.csv_s + rows.csv_create;
  res->record_h5 = rows.h5_s + rows.h5_create;
  res->total = rr.run_wall_s - res->record_h5;
  res->rows = rows.rows;
  res->columns = sc_recorder_columns(s, NULL, NULL, &err);
  if (!bench_recording_finish(&rows, &err)) goto done;
  res->finish_csv = rows.finish_csv;
  res->finish_h5 = rows.finish_h5;
  res->bytes_csv = rows.bytes_csv;
  res->bytes_h5 = rows.bytes_h5;
  res->other = res->total - res->p.before - res->p.forces - res->p.step -
               res->p.after - res->record;
  // The force elements alone, at the end state held (the same state for
  // every repeat, no dynamics in between): the best of 20 batches of 500.
  res->frozen = INFINITY;
  for (int b = 0; b < 20; ++b) {
    double f0 = now();
    // The registry is the sim's: applying it only adds forces and moves
    // SID states, which this measurement may.
    scForceRegistry *reg = (scForceRegistry *)sc_sim_forces(s);
    for (int k = 0; k < 500; ++k) sc_force_registry_apply(reg, o.dt);
    res->frozen = fmin(res->frozen, (now() - f0) / 500.0);
  }
  res->sim_s = sc_sim_time(s);
  res->steps = sc_sim_steps(s);
  res->end_rpm = probe(s, ".engine_speed[rpm]");
  res->end_kmh = 3.6 * probe(s, "vehicle.speed[m/s]");
  if (cen) census(s, cen);
  rc = 0;
done:
  if (rc) fprintf(stderr, "global_car_bench: %s\n", err.message);
  bench_recording_close(&rows); // finished or discarded
  sc_sim_destroy(s);
  sc_sim_inputs_free(in);
  return rc;
}

// Each figure of *lo becomes the smaller of it and r's: the best of the
// repeats a column (the machine's load bursts hit single columns).
static void keep_min(Result *lo, const Result *r) {
  lo->settle = fmin(lo->settle, r->settle);
  lo->total = fmin(lo->total, r->total);
  lo->p.before = fmin(lo->p.before, r->p.before);
  lo->p.forces = fmin(lo->p.forces, r->p.forces);
  lo->p.step = fmin(lo->p.step, r->p.step);
  lo->p.after = fmin(lo->p.after, r->p.after);
  lo->record = fmin(lo->record, r->record);
  lo->record_h5 = fmin(lo->record_h5, r->record_h5);
  lo->finish_csv = fmin(lo->finish_csv, r->finish_csv);
  lo->finish_h5 = fmin(lo->finish_h5, r->finish_h5);
  lo->frozen = fmin(lo->frozen, r->frozen);
  lo->other = fmin(lo->other, r->other);
}

static void print_row(const char *name, const Result *r) {
  const scSimProfile *p = &r->p;
  double other = r->other;
  double us = 1e6 / (double)r->steps; // s of the run to us per step
  printf("%-14s %6.2f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.2f %7.0f "
         "%6.1f\n", name, r->sim_s / r->total, r->total,
         p->before, p->forces, p->step, p->after, r->record,
         other, r->settle, r->end_rpm, r->end_kmh);
  printf("%-14s %6s %7.1f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f   (us/step)\n",
         "", "", r->total * us, (p->before) * us, p->forces * us,
         p->step * us, p->after * us, r->record * us, other * us);
}

// The file's model with its sidcar:engine's model attribute set to `which`
// ("reduced" or "multibody"), the rest as written (run --set's way).
// A multibody engine's crank pins hang on the crankshaft, which a reduced
// sidcar:rotors would take out of ODE: the rotors go multibody with it.
static scModel *load_engine_model(const char *urdf, const char *which,
                                  const char *rotors, scError *err) {
  char key[160];
  snprintf(key, sizeof key, "%.100s.model", rotors ? rotors : "");
  const scOverride ov[2] = {{"engine.model", which}, {key, "multibody"}};
  bool both = rotors && strcmp(which, "multibody") == 0;
  return sc_model_load_urdf_set(urdf, NULL, ov, both ? 2 : 1, err);
}

static void print_census(const char *name, const Census *c) {
  printf("%s: %d moving bodies, %d joints (%d hinge, %d slider, %d ball, %d "
         "transmission, %d amotor, %d contact), %d rows, %d islands "
         "(rows/bodies/joints, a body's root link):", name, c->bodies,
         c->joints, c->by_type[dJointTypeHinge], c->by_type[dJointTypeSlider],
         c->by_type[dJointTypeBall], c->by_type[dJointTypeTransmission],
         c->by_type[dJointTypeAMotor], c->by_type[dJointTypeContact], c->rows,
         c->islands);
  for (int i = 0; i < c->islands; ++i)
    printf("%s %d/%d/%d %s", i ? "," : "", c->island[i].rows,
           c->island[i].bodies, c->island[i].joints, c->island[i].link);
  printf("\n");
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  double duration = argc > 2 ? atof(argv[2]) : 0.0;
  const char *only = argc > 3 ? argv[3] : NULL;
  if (repeats < 1) repeats = 1;
  scError err = {{0}};
  const char *urdf = SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf";
  scModel *m = sc_model_load_urdf(urdf, NULL, &err);
  scModel *mv = m ? sc_model_load_urdf(urdf, NULL, &err) : NULL;
  // issue 13: the file's engine model against the other one
  bool file_reduced = m && m->nengine > 0 && m->engine[0].reduced;
  const char *other = file_reduced ? "multibody" : "reduced";
  scModel *mo = mv ? load_engine_model(urdf, other,
                                       m->nrotors > 0 ? m->rotors[0].name
                                                      : NULL, &err)
                   : NULL;
  scScenario *sc = mo ? sc_scenario_load(
      SIDCAR_SOURCE_DIR "/vehicles/startup_flat.yaml", &err) : NULL;
  if (!sc) {
    fprintf(stderr, "global_car_bench: %s\n", err.message);
    return 1;
  }
  make_viscous(mv);
  if (!(duration > 0.0)) duration = sc->duration > 0.0 ? sc->duration : 1.0;
  int nchan = m->nsid + 6 * m->nbushing + m->nshaft;
  printf("global_car startup_flat: %g s at dt = %g s, a row every %d steps, "
         "best of %d; %d SID channels (%d sidcar:sid, %d bushings, %d "
         "shafts); times in s\n", duration, sc->dt > 0 ? sc->dt : 1e-4,
         kRecordEvery, repeats, nchan, m->nsid, m->nbushing, m->nshaft);
  char other_name[32];
  snprintf(other_name, sizeof other_name, "sid, %.9s", other);
  // and the file's sidcar:rotors model against the other one
  bool has_rotors = m->nrotors > 0;
  bool rot_reduced = has_rotors && m->rotors[0].reduced;
  const char *rot_other = rot_reduced ? "multibody" : "reduced";
  scModel *mr = NULL;
  if (has_rotors) {
    char key[160];
    snprintf(key, sizeof key, "%.100s.model", m->rotors[0].name);
    const scOverride ov = {key, rot_other};
    mr = sc_model_load_urdf_set(urdf, NULL, &ov, 1, &err);
    if (!mr) {
      fprintf(stderr, "global_car_bench: %s\n", err.message);
      return 1;
    }
  }
  char rot_name[32];
  snprintf(rot_name, sizeof rot_name, "sid, rot %.9s", rot_other);
  const struct { const char *name; const scModel *m; } cases[] = {
      {"sid", m},
      {"linear (base)", mv},
      {other_name, mo},
      {rot_name, mr},
  };
  enum { kCases = 4 };
  Result best[kCases];
  memset(best, 0, sizeof best);
  Census cen, cen_other, cen_rot;
  memset(&cen_other, 0, sizeof cen_other);
  memset(&cen_rot, 0, sizeof cen_rot);
  for (int k = 0; k < repeats; ++k) {
    for (int c = 0; c < kCases; ++c) {
      if (only && strncmp(cases[c].name, only, strlen(only)) != 0) continue;
      if (!cases[c].m) continue;
      Result r;
      Census *want = NULL;
      if (k == 0 && (c == 0 || only)) want = &cen;
      if (k == 0 && c == 2 && !only) want = &cen_other;
      if (k == 0 && c == 3 && !only) want = &cen_rot;
      if (run(cases[c].m, sc, duration, &r, want))
        return 1;
      if (k == 0) best[c] = r;
      else keep_min(&best[c], &r);
    }
  }
  printf("%-14s %6s %7s %7s %7s %7s %7s %7s %7s %7s %7s %6s\n",
         "SID channels", "RTF", "total", "collide", "forces", "dWStep",
         "after", "record", "other", "settle", "end rpm", "km/h");
  for (int c = 0; c < kCases; ++c)
    if (best[c].total > 0.0) print_row(cases[c].name, &best[c]);
  if (!only) {
    // Each figure the best of its repeats; the force elements also at the
    // end state held (no dynamics, no load bursts in between).
    double df = best[0].p.forces - best[1].p.forces;
    const double frozen[2] = {best[0].frozen, best[1].frozen};
    printf("SID / linear: force elements %.2f in the run (best of each), "
           "%.2f at the end state held (%.2f / %.2f us a call); whole run "
           "%.3f\n", best[0].p.forces / best[1].p.forces, frozen[0] / frozen[1],
           frozen[0] * 1e6, frozen[1] * 1e6, best[0].total / best[1].total);
    printf("SID's own cost: %.2f us/step in the run, %.2f us/step held; "
           "%.1f %% (%.1f %% held) of the SID run's %.1f us/step\n",
           df * 1e6 / (double)best[0].steps, (frozen[0] - frozen[1]) * 1e6,
           100.0 * df / best[0].total,
           100.0 * (frozen[0] - frozen[1]) * (double)best[0].steps /
               best[0].total,
           best[0].total * 1e6 / (double)best[0].steps);
  }
  // Recording in each format: its rows and its finish, as a share of the
  // step that writes it (the step without recording plus its cost).
  const Result *rb = best[0].total > 0.0 ? &best[0] : &best[1];
  double bare = rb->total - rb->record; // the run without recording [s]
  double csv_s = rb->record + rb->finish_csv, h5_s = rb->record_h5 +
                                                     rb->finish_h5;
  printf("recording (%s, each its best): a row of %d columns every %d steps, "
         "%ld rows\n", rb == &best[0] ? "sid" : "linear", rb->columns,
         kRecordEvery, rb->rows);
  printf("  csv  %7.1f us a row, finish %6.3f s: %6.2f us/step = %5.2f %% of "
         "the step; channels.csv %6.1f MB\n", 1e6 * rb->record / rb->rows,
         rb->finish_csv, 1e6 * csv_s / rb->steps,
         100.0 * csv_s / (bare + csv_s), 1e-6 * rb->bytes_csv);
  printf("  hdf5 %7.1f us a row, finish %6.3f s: %6.2f us/step = %5.2f %% of "
         "the step; channels.h5  %6.1f MB; hdf5 / csv: time %.3f, size %.3f\n",
         1e6 * rb->record_h5 / rb->rows, rb->finish_h5,
         1e6 * h5_s / rb->steps, 100.0 * h5_s / (bare + h5_s),
         1e-6 * rb->bytes_h5, h5_s / csv_s, rb->bytes_h5 / rb->bytes_csv);
  double sim_s = best[0].total > 0.0 ? best[0].sim_s : best[1].sim_s;
  char what[64];
  snprintf(what, sizeof what, "ODE at t = %g s, %s engine", sim_s,
           file_reduced ? "reduced" : "multibody");
  print_census(what, &cen);
  if (best[2].total > 0.0) {
    snprintf(what, sizeof what, "ODE at t = %g s, %s engine", sim_s, other);
    print_census(what, &cen_other);
    printf("engine models: %s / file's (%s) whole step %.3f, dWorldStep "
           "%.3f\n", other, file_reduced ? "reduced" : "multibody",
           best[2].total / best[0].total, best[2].p.step / best[0].p.step);
  }
  if (best[3].total > 0.0) {
    snprintf(what, sizeof what, "ODE at t = %g s, %s rotors", sim_s,
             rot_other);
    print_census(what, &cen_rot);
    printf("rotors models: %s / file's (%s) whole step %.3f, dWorldStep "
           "%.3f; file's (%s) / MuJoCo tree step: see below\n", rot_other,
           rot_reduced ? "reduced" : "multibody",
           best[3].total / best[0].total, best[3].p.step / best[0].p.step,
           rot_reduced ? "reduced" : "multibody");
  }
  double chain = bench_ode_chain_step_s(repeats, 5000);
  char mj_what[256];
  double tree = bench_mujoco_tree_step_s(repeats, 20000, mj_what,
                                         sizeof mj_what);
  double car_step = rb->total / (double)rb->steps;
  printf("baselines (the same 30 bodies on 30 hinges, dt = 1e-4 s): ODE "
         "dWorldStep chain %.1f us/step; ", chain * 1e6);
  if (isfinite(tree))
    printf("%s hinge tree (mj_step) %.2f us/step\n", mj_what, tree * 1e6);
  else
    printf("MuJoCo hinge tree %s\n", mj_what);
  const Result *rs = best[0].total > 0.0 ? &best[0] : &best[1];
  printf("settle (%s): %.2f s wall for %.3g s simulated (%.3g s wall a "
         "simulated s); the fastest body at its end %.2g m/s or rad/s, "
         "force residual %.2g of a body's weight\n",
         rs == &best[0] ? "sid" : "linear", rs->settle, rs->settle_sim,
         rs->settle / rs->settle_sim, rs->settle_speed, rs->settle_force);
  // The CLI's job as a user times it (only with both cases: one case is
  // for profiling it), with and without frames, round robin, each figure
  // the best of the repeats.
  CliJob plain = {0}, framed = {0};
  bool have_cli = false, cli_failed = false;
  if (!only) {
    for (int k = 0; k < repeats && !cli_failed; ++k) {
      CliJob a, b;
      if (!bench_cli_job(SIDCAR_CLI, SIDCAR_SOURCE_DIR, duration, false, &a) ||
          !bench_cli_job(SIDCAR_CLI, SIDCAR_SOURCE_DIR, duration, true, &b)) {
        cli_failed = true; // said on stderr; the other figures still print
        break;
      }
      if (k == 0) {
        plain = a, framed = b;
        continue;
      }
      plain.process_s = fmin(plain.process_s, a.process_s);
      plain.load_s = fmin(plain.load_s, a.load_s);
      plain.settle_s = fmin(plain.settle_s, a.settle_s);
      plain.run_s = fmin(plain.run_s, a.run_s);
      framed.process_s = fmin(framed.process_s, b.process_s);
      framed.load_s = fmin(framed.load_s, b.load_s);
      framed.settle_s = fmin(framed.settle_s, b.settle_s);
      framed.run_s = fmin(framed.run_s, b.run_s);
    }
  }
  if (!only && !cli_failed) {
    have_cli = true;
    printf("sidcar run (%s, --record-every 20, %g s), process wall / load / "
           "settle / run after t = 0 [s]:\n", SIDCAR_CLI, duration);
    printf("  without frames %7.2f %7.3f %7.2f %7.2f\n", plain.process_s,
           plain.load_s, plain.settle_s, plain.run_s);
    printf("  with frames    %7.2f %7.3f %7.2f %7.2f  (%d frames, --follow "
           "body --arrows)\n", framed.process_s, framed.load_s,
           framed.settle_s, framed.run_s, framed.frames);
  }
  // Issue 13's goals, each a ratio read from this run (the issue's own
  // figures, its machine, in brackets).
  printf("issue 13's goals, this run:\n");
  if (isfinite(tree))
    printf("  whole-car step / MuJoCo tree step  %6.2f  (goal <= 2; issue "
           "285 / 40 us = 7.1)\n", car_step / tree);
  else
    printf("  whole-car step / MuJoCo tree step     n/a  (baseline %s)\n",
           mj_what);
  printf("  whole-car step / ODE chain step    %6.3f  (issue 285 / 610 us "
         "= 0.47)\n", car_step / chain);
  if (have_cli)
    printf("  load + settle / run wall (CLI)     %6.3f  (goal <= 0.10; "
           "issue 26 / 30.8 s = 0.84)\n",
           (plain.load_s + plain.settle_s) / plain.run_s);
  printf("  settle / run wall (in process)     %6.3f  (sc_run, no load)\n",
         rs->settle / rs->total);
  printf("  recording, a row every 20 steps    %5.2f %% CSV (goal <= 6 %%), "
         "%5.2f %% HDF5 (goal <= 3 %%); issue: 13 %% CSV\n",
         100.0 * csv_s / (bare + csv_s), 100.0 * h5_s / (bare + h5_s));
  if (have_cli) {
    printf("  frames / no frames (process wall)  %6.2f  (goal <= 1.2)\n",
           framed.process_s / plain.process_s);
    // End to end against the 56.7 s, machine-free: in steps of the
    // baselines timed here (the machine: 56.7 s = 1.42e6 MuJoCo
    // tree steps of 40 us, 9.3e4 ODE chain steps of 610 us). Only the
    // scenario's whole 12.5 s is the job.
    bool whole = fabs(duration - 12.5) < 1e-9;
    double ode_steps = plain.process_s / chain;
    printf("  end to end %.2f s%s: %.3g ODE chain steps (issue 56.7 s = "
           "9.30e4: %.2fx faster)", plain.process_s,
           whole ? "" : " (not the issue's 12.5 s job)", ode_steps,
           56.7 / 610e-6 / ode_steps);
    if (isfinite(tree))
      printf(", %.3g MuJoCo tree steps (issue 1.42e6: %.2fx faster)",
             plain.process_s / tree, 56.7 / 40e-6 / (plain.process_s / tree));
    printf("; goal >= 5x\n");
  }
  sc_scenario_free(sc);
  sc_model_free(m);
  sc_model_free(mv);
  sc_model_free(mo);
  sc_model_free(mr);
  return cli_failed ? 1 : 0;
}
