// The recorder alone on the car's real states: vehicles/startup_flat.yaml
// on vehicles/global_car.urdf, a row every 20 steps recorded twice, into
// channels.csv and channels.h5, each row timed apart, then both finished
// (summary.json, the files in place). Prints the CPU microseconds a row of
// each format and its finish, best of `repeats` runs (each figure its own
// best: this shared machine's load bursts hit single runs). The whole
// car's bench (global_car_bench) gives the same figures as a share of the
// step; this one runs only the car, for profiling (perf record) and for
// comparing builds of the recorder run after run (docs/benchmarks.md).
// The rows' and the finish's timing: recording_timing.h (shared with
// global_car_bench).
// Usage: recorder_bench [repeats [duration_s]]  (defaults 3, 12.5 s)
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "sidcar/recorder.h"
#include "sidcar/run.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"

#include "recording_timing.h"

enum { kRecordEvery = 20 };

// This thread's CPU time (user and system) [s]: the other sessions on this
// shared machine's two cores preempt it, and wall time would count that.
static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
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
    scSimOptions o;
    scRunOptions ro;
    bench_run_options(sc, duration, kRecordEvery, &o, &ro);
    BenchRecording r;
    if (!bench_recording_open(&r, "recorder_bench", now, &ro))
      return 1;
    scSim *s = sc_sim_create(m, &o, &err);
    scSimInputs *in = s ? sc_sim_inputs_create(s, sc, &err) : NULL;
    scRunResult rr;
    bool ok = in != NULL;
    if (ok) {
      ro.inputs = in;
      ok = sc_run(s, &ro, &rr);
      if (!ok) err = rr.error;
    }
    if (ok) {
      columns = sc_recorder_columns(s, NULL, NULL, &err);
      ok = bench_recording_finish(&r, &err);
    }
    bench_recording_close(&r);
    sc_sim_inputs_free(in);
    sc_sim_destroy(s);
    if (!ok) {
      fprintf(stderr, "recorder_bench: %s\n", err.message);
      return 1;
    }
    rows = r.rows;
    bytes[0] = r.bytes_csv;
    bytes[1] = r.bytes_h5;
    const double t[6] = {r.csv_s / (double)rows, r.h5_s / (double)rows,
                         r.finish_csv, r.finish_h5, r.csv_create,
                         r.h5_create};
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
