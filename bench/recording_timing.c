// The recording's cost in the car's benches (see recording_timing.h).
#include "recording_timing.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sidcar/sim_kind.h"

void bench_run_options(const scScenario *sc, double duration_s,
                       long record_every, scSimOptions *o, scRunOptions *ro) {
  *o = sc_sim_default_options();
  sc_run_defaults(sc, o, ro);
  ro->duration_s = duration_s;
  ro->record_every = record_every;
  sc_run_couple(o, ro);
}

// One row into both (ro->row).
static bool record_row(void *user, const scSim *s, scError *err) {
  BenchRecording *b = user;
  if (!b->csv) {
    long planned = sc_run_rows(b->ro, sc_sim_options(s)->dt);
    double c0 = b->clock();
    b->csv = sc_recorder_create_planned(s, b->dir_csv, NULL, SC_RECORD_CSV,
                                        planned, err);
    double c1 = b->clock();
    b->h5 = b->csv ? sc_recorder_create_planned(s, b->dir_h5, NULL,
                                                SC_RECORD_HDF5, planned, err)
                   : NULL;
    b->csv_create = c1 - c0;
    b->h5_create = b->clock() - c1;
    if (!b->h5) return false;
  }
  double t0 = b->clock();
  bool ok = sc_recorder_row(b->csv, err);
  double t1 = b->clock();
  ok = ok && sc_recorder_row(b->h5, err);
  b->csv_s += t1 - t0;
  b->h5_s += b->clock() - t1;
  b->rows++;
  return ok;
}

bool bench_recording_open(BenchRecording *b, const char *name,
                          double (*clock)(void), scRunOptions *ro) {
  memset(b, 0, sizeof *b);
  b->clock = clock;
  b->ro = ro;
  ro->row = record_row;
  ro->user = b;
  snprintf(b->dir_csv, sizeof b->dir_csv, "/tmp/%s.XXXXXX", name);
  snprintf(b->dir_h5, sizeof b->dir_h5, "/tmp/%s_h5.XXXXXX", name);
  if (!mkdtemp(b->dir_csv)) {
    perror("mkdtemp");
    b->dir_csv[0] = b->dir_h5[0] = 0;
    return false;
  }
  if (!mkdtemp(b->dir_h5)) {
    perror("mkdtemp");
    b->dir_h5[0] = 0;
    return false;
  }
  return true;
}

// Finishes rec, then removes its files: its time [s] (-1 on failure) and
// the channels file's size in *bytes.
static double finish(const BenchRecording *b, scRecorder *rec,
                     const char *dir, scRecordFormat f, double *bytes,
                     scError *err) {
  scRunFacts facts = {.status = "ok"};
  double t0 = b->clock();
  if (!sc_recorder_finish(rec, &facts, err)) return -1.0;
  double took = b->clock() - t0;
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, sc_recorder_file_name(f));
  struct stat st;
  *bytes = stat(path, &st) == 0 ? (double)st.st_size : NAN;
  unlink(path);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  unlink(path);
  return took;
}

bool bench_recording_finish(BenchRecording *b, scError *err) {
  if (!b->csv || !b->h5) {
    sc_error_set(err, "no row was recorded");
    return false;
  }
  b->finish_csv = finish(b, b->csv, b->dir_csv, SC_RECORD_CSV, &b->bytes_csv,
                         err);
  b->finish_h5 = b->finish_csv < 0.0
                     ? -1.0
                     : finish(b, b->h5, b->dir_h5, SC_RECORD_HDF5,
                              &b->bytes_h5, err);
  return b->finish_h5 >= 0.0;
}

void bench_recording_close(BenchRecording *b) {
  sc_recorder_destroy(b->csv);
  sc_recorder_destroy(b->h5);
  b->csv = b->h5 = NULL;
  if (b->dir_csv[0]) rmdir(b->dir_csv);
  if (b->dir_h5[0]) rmdir(b->dir_h5);
}
