// The recorder alone on the car's real states: vehicles/startup_flat.yaml
// on vehicles/global_car.urdf, a row every 20 steps recorded twice, into
// channels.csv and channels.h5, each row timed apart, then both finished
// (summary.json, the files in place). Prints the CPU microseconds a row of
// each format and its finish, best of `repeats` runs (each figure its own
// best: this shared machine's load bursts hit single runs). The whole
// car's bench (global_car_bench) gives the same figures as a share of the
// step; this one runs only the car, for profiling (perf record) and for
// comparing builds of the recorder run after run (docs/benchmarks.md).
// Usage: recorder_bench [repeats [duration_s]]  (defaults 3, 12.5 s)
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sidcar/recorder.h"
#include "sidcar/run.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"

enum { kRecordEvery = 20 };

// This thread's CPU time (user and system) [s]: the other sessions on this
// shared machine's two cores preempt it, and wall time would count that.
static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct Rows {
  const char *dir_csv, *dir_h5;
  scRecorder *csv, *h5;
  double csv_s, h5_s; // CPU time of each one's rows [s]
  double csv_create, h5_create; // CPU time of each one's creation [s]
  long rows;
} Rows;

static bool bench_row(void *user, const scSim *s, scError *err) {
  Rows *b = user;
  // Made at the first row, as `sidcar run` does; timed apart.
  if (!b->csv) {
    double c0 = now();
    if (!(b->csv = sc_recorder_create(s, b->dir_csv, err))) return false;
    double c1 = now();
    b->h5 = sc_recorder_create_format(s, b->dir_h5, NULL, SC_RECORD_HDF5,
                                      err);
    b->csv_create = c1 - c0;
    b->h5_create = now() - c1;
    if (!b->h5) return false;
  }
  double t0 = now();
  bool ok = sc_recorder_row(b->csv, err);
  double t1 = now();
  ok = ok && sc_recorder_row(b->h5, err);
  b->csv_s += t1 - t0;
  b->h5_s += now() - t1;
  b->rows++;
  return ok;
}

// Finishes rec and removes its files: its CPU time [s], -1 on failure.
static double finish(scRecorder *rec, const char *dir, scRecordFormat f,
                     double *bytes, scError *err) {
  scRunFacts facts = {.status = "ok"};
  double t0 = now();
  if (!sc_recorder_finish(rec, &facts, err)) return -1.0;
  double wall = now() - t0;
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, sc_recorder_file_name(f));
  struct stat st;
  *bytes = stat(path, &st) == 0 ? (double)st.st_size : NAN;
  unlink(path);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  unlink(path);
  return wall;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  double duration = argc > 2 ? atof(argv[2]) : 12.5;
  if (repeats < 1) repeats = 1;
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf",
                                  NULL, &err);
  scScenario *sc = m ? sc_scenario_load(
      SIDCAR_SOURCE_DIR "/vehicles/startup_flat.yaml", &err) : NULL;
  if (!sc) {
    fprintf(stderr, "recorder_bench: %s\n", err.message);
    return 1;
  }
  double best[6] = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY,
                    INFINITY};
  double bytes[2] = {0.0, 0.0};
  long rows = 0;
  int columns = 0;
  for (int k = 0; k < repeats; ++k) {
    char dir[] = "/tmp/recorder_bench.XXXXXX";
    char dir_h5[] = "/tmp/recorder_bench_h5.XXXXXX";
    if (!mkdtemp(dir) || !mkdtemp(dir_h5)) {
      perror("mkdtemp");
      return 1;
    }
    scSimOptions o = sc_sim_default_options();
    scRunOptions ro;
    sc_run_defaults(sc, &o, &ro);
    ro.duration_s = duration;
    ro.record_every = kRecordEvery;
    sc_run_couple(&o, &ro); // as `sidcar run --record-every` does
    scSim *s = sc_sim_create(m, &o, &err);
    scSimInputs *in = s ? sc_sim_inputs_create(s, sc, &err) : NULL;
    Rows r = {dir, dir_h5, NULL, NULL, 0.0, 0.0, 0.0, 0.0, 0};
    scRunResult rr;
    bool ok = in != NULL;
    if (ok) {
      ro.inputs = in;
      ro.row = bench_row;
      ro.user = &r;
      ok = sc_run(s, &ro, &rr);
      if (!ok) err = rr.error;
    }
    double fin[2] = {-1.0, -1.0};
    if (ok) {
      columns = sc_recorder_columns(s, NULL, NULL, &err);
      fin[0] = finish(r.csv, dir, SC_RECORD_CSV, &bytes[0], &err);
      fin[1] = fin[0] < 0.0 ? -1.0
                            : finish(r.h5, dir_h5, SC_RECORD_HDF5, &bytes[1],
                                     &err);
      ok = fin[1] >= 0.0;
    }
    sc_recorder_destroy(r.csv);
    sc_recorder_destroy(r.h5);
    sc_sim_inputs_free(in);
    sc_sim_destroy(s);
    rmdir(dir);
    rmdir(dir_h5);
    if (!ok) {
      fprintf(stderr, "recorder_bench: %s\n", err.message);
      return 1;
    }
    rows = r.rows;
    const double t[6] = {r.csv_s / (double)rows, r.h5_s / (double)rows,
                         fin[0], fin[1], r.csv_create, r.h5_create};
    for (int i = 0; i < 6; ++i) best[i] = fmin(best[i], t[i]);
  }
  printf("recorder_bench: %ld rows of %d columns (a row every %d steps, "
         "%g s), best of %d\n", rows, columns, kRecordEvery, duration,
         repeats);
  // The whole cost a row: creation and finish spread over the rows.
  for (int f = 0; f < 2; ++f)
    printf("  %-4s %6.2f us a row, create %6.3f s, finish %6.3f s: all "
           "%6.2f us a row; %6.1f MB\n", f ? "hdf5" : "csv", 1e6 * best[f],
           best[4 + f], best[2 + f],
           1e6 * (best[f] + (best[4 + f] + best[2 + f]) / (double)rows),
           1e-6 * bytes[f]);
  sc_scenario_free(sc);
  sc_model_free(m);
  return 0;
}
