// A sweep's results: each point's metrics from its summary.json and
// channels.csv, the merged DIR/sweep.csv, the sensitivities (the slope of
// ln metric over ln parameter, least squares) in DIR/sensitivities.csv and
// a plot of each metric over each parameter in DIR/plots/ (docs/sweep.md).
#ifndef SIDCAR_CLI_SWEEP_TABLE_H
#define SIDCAR_CLI_SWEEP_TABLE_H

#include <stdbool.h>
#include <stdio.h>

#include "sidcar/error.h"
#include "sweep_point.h"
#include "sweep_spec.h"

// Collects every point and writes sweep.csv, sensitivities.csv and the
// plots (plots: false leaves them out). A summary goes to out. counts[k]:
// how many points have status k (ok, diverged, failed, timeout,
// interrupted, pending), NULL: not wanted.
bool sweep_table_write(const SweepSpec *s, const SweepPlan *p, bool plots,
                       FILE *out, int counts[6], scError *err);

extern const char *const sweep_status_names[6];

#endif
