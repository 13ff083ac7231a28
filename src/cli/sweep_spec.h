// A sweep spec (docs/sweep.md): the model, the run, the parameters, the
// design and the metrics, read from YAML with the scenarios' reader
// (sidcar/yaml_doc.h); and the design's points.
#ifndef SIDCAR_CLI_SWEEP_SPEC_H
#define SIDCAR_CLI_SWEEP_SPEC_H

#include <stdbool.h>

#include "sidcar/error.h"

typedef struct SweepParam {
  char *name;
  int line;       // of its key in the spec
  int nset;       // the --set names it sets, each to the point's value
  char **set;
  int nlevel;     // factorial: its levels, as --set writes them
  char **level;
  bool numeric;   // every level (or the bounds) a number
  bool has_bounds; // lhs: drawn in [lo, hi]
  double lo, hi;
  bool log;       // range steps / lhs draws even in log(value)
} SweepParam;

typedef enum SweepStat {
  STAT_STATIC, STAT_PEAK, STAT_RMS, STAT_MAX, STAT_MIN, STAT_MAX_T,
  STAT_MIN_T, STAT_MEAN, STAT_P2P, STAT_STD, STAT_COUNT
} SweepStat;
extern const char *const sweep_stat_names[STAT_COUNT];

typedef struct SweepMetric {
  char *name;
  int line;
  char *summary;    // a summary.json field ("settle.simulated_s"), or NULL
  char *channel;    // a channels.csv column, with stat
  SweepStat stat;
  bool window;      // over t0 <= t <= t1 [s] of channels.csv
  double t0, t1;
} SweepMetric;

typedef struct SweepSpec {
  char *path;       // the spec file
  char *model;      // absolute
  char *scenario;   // absolute, or NULL
  int nrun;         // options of sidcar run: "--duration", "1", ...
  char **run;
  int nparam;
  SweepParam *param;
  bool lhs;         // else full factorial
  int lhs_points;
  unsigned long long seed;
  int nmetric;
  SweepMetric *metric;
  int chunk;        // slurm: points per array task
  int nsbatch;      // slurm: options for sbatch
  char **sbatch;
  // The design: npoint rows of nparam values (text, as --set takes them).
  int npoint;
  char ***value;
} SweepSpec;

// Reads the spec and makes its design; false with "spec:line: ..." in err.
// Names and values are checked against the model (each point loads with
// its --set) and the metrics' channels against the run's columns.
bool sweep_spec_load(const char *path, SweepSpec *s, scError *err);
void sweep_spec_free(SweepSpec *s);

#endif
