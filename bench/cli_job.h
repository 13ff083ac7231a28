// The CLI's job as a user runs it: the built `sidcar` program spawned on
// vehicles/global_car.urdf with vehicles/startup_flat.yaml, as
// tools/main.sh runs it (a row every 20 steps; with frames: --frames
// --follow body --arrows), into a temporary folder removed afterwards.
#ifndef SIDCAR_BENCH_CLI_JOB_H
#define SIDCAR_BENCH_CLI_JOB_H

#include <stdbool.h>

typedef struct CliJob {
  double process_s; // the process's wall time, spawn to exit [s]
  double load_s;    // summary.json measured.load_wall_s [s]
  double settle_s;  // ... settle_wall_s [s]
  double run_s;     // ... wall_time_s: the run after t = 0 [s]
  int frames;       // frame files written
} CliJob;

// Runs `sidcar` (its path) on the source tree's car for duration_s
// simulated seconds (<= 0: the scenario's), with frames or not. False
// with a message on stderr when it could not run or did not exit 0.
bool bench_cli_job(const char *sidcar, const char *source_dir,
                   double duration_s, bool frames, CliJob *out);

#endif
