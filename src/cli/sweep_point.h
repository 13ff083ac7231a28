// A sweep's points as runs: the plan (what each point runs, written to
// DIR/plan.txt so that a Slurm task can read it), running one point as a
// child `sidcar run` of this very program (/proc/self/exe) into
// DIR/points/pNNNN/, and what became of it (docs/sweep.md).
#ifndef SIDCAR_CLI_SWEEP_POINT_H
#define SIDCAR_CLI_SWEEP_POINT_H

#include <stdbool.h>
#include <sys/types.h>

#include "sidcar/error.h"
#include "sweep_spec.h"

typedef struct SweepPlan {
  char *dir;       // the sweep's folder, absolute
  char *spec;      // the spec file, absolute, and its FNV-1a 64
  char spec_hash[17];
  char *model;     // absolute
  char *scenario;  // absolute, or NULL
  int nargs;       // sidcar run's arguments before the point's --set
  char **args;
  int npoint;
  int nset;        // --set NAME=VALUE of each point: set[i][0..nset)
  char ***set;
} SweepPlan;

// The plan of a spec's design in folder dir (made absolute: it must exist).
bool sweep_plan_make(const SweepSpec *s, const char *dir, SweepPlan *p,
                     scError *err);
// DIR/plan.txt (written whole) and back.
bool sweep_plan_write(const SweepPlan *p, scError *err);
bool sweep_plan_read(const char *dir, SweepPlan *p, scError *err);
void sweep_plan_free(SweepPlan *p);

// DIR/points/pNNNN (4 digits at least) of point i.
void sweep_point_dir(const SweepPlan *p, int i, char *out, size_t cap);
// The full argument list of point i's `sidcar run` (after "run"):
// malloc'd array of pointers into p and *buf (free both); its count.
int sweep_point_argv(const SweepPlan *p, int i, char ***argv, char **buf);

// Starts point i: its folder made, its old point.txt removed, `sidcar run`
// spawned with stdout and stderr in its run.log. The child's pid, or -1.
pid_t sweep_point_start(const SweepPlan *p, int i, scError *err);
// Records how point i's child ended (waitpid's status; timed_out: it was
// stopped for its time limit) in its point.txt (written whole).
void sweep_point_finish(const SweepPlan *p, int i, int status, double wall_s,
                        bool timed_out);
// Runs point i to its end (no time limit): a Slurm task's work.
void sweep_point_run(const SweepPlan *p, int i);

// What became of point i.
typedef struct PointState {
  char status[16];    // ok, diverged, failed, timeout, interrupted, pending
  bool done;          // ok or diverged from this plan: not run again
  bool have_summary;  // a summary.json of this plan's point
  double wall_s;      // measured (NaN unknown)
  char host[128];     // measured ("" unknown)
} PointState;

// slurm_log: the Slurm task's output file of the point (NULL: none).
void sweep_point_state(const SweepPlan *p, int i, PointState *st);

// mkdir -p: the folder and those above it (0777, the umask applies).
bool sweep_make_dirs(const char *path);
// Seconds since an arbitrary start (CLOCK_MONOTONIC).
double sweep_now(void);

#endif
