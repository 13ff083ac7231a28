// The recording's cost in the car's benches (global_car_bench,
// recorder_bench): every row recorded twice, into channels.csv and
// channels.h5 in two temporary folders, each recorder made at the first
// row (as `sidcar run` makes it, with the run's planned rows) and each
// timed apart on the bench's clock; then both finished (summary.json, the
// files in place), timed, their sizes read and the files removed.
#ifndef SIDCAR_BENCH_RECORDING_TIMING_H
#define SIDCAR_BENCH_RECORDING_TIMING_H

#include <stdbool.h>

#include "sidcar/recorder.h"
#include "sidcar/run.h"

typedef struct BenchRecording {
  double (*clock)(void);  // the bench's clock [s] (wall or thread CPU)
  const scRunOptions *ro; // the run (its rows planned at the first row)
  char dir_csv[64], dir_h5[64]; // the temporary folders
  scRecorder *csv, *h5;
  double csv_s, h5_s;     // each one's rows, their creation apart [s]
  double csv_create, h5_create; // each one's creation, at the first row [s]
  double finish_csv, finish_h5; // each one's sc_recorder_finish [s]
  double bytes_csv, bytes_h5;   // the files' sizes when finished [bytes]
  long rows;              // rows recorded
} BenchRecording;

// The options of a run as `sidcar run --duration D --record-every N` sets
// them for scenario sc: its defaults, then the coupled sim options.
void bench_run_options(const scScenario *sc, double duration_s,
                       long record_every, scSimOptions *o, scRunOptions *ro);

// Makes the two folders (/tmp/NAME.XXXXXX, /tmp/NAME_h5.XXXXXX) and sets
// ro's row callback to record into both (the rows planned as `sidcar run`
// plans them: sc_run_rows of ro at the sim's dt); false with a message on
// stderr when it cannot.
bool bench_recording_open(BenchRecording *b, const char *name,
                          double (*clock)(void), scRunOptions *ro);

// Finishes both (the CSV first), timed: their times and sizes in b.
bool bench_recording_finish(BenchRecording *b, scError *err);

// Frees both recorders (what is not finished is discarded) and removes
// the folders.
void bench_recording_close(BenchRecording *b);

#endif
