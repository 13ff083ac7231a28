/// @file scenario.h
/// A scenario: a YAML file of time tables of driver and test-bench commands
/// (starter, fuel, throttle, clutch, gear, a shaker's position, ...), read
/// with libyaml. Format (docs/scenarios.md):
///
///     # engine_start: crank, fire, idle
///     duration: 3.0        # s (optional; the command line may override)
///     dt: 1.0e-4           # s (optional)
///     slope: 15            # road grade % (optional; a ground plane)
///     inputs:
///       starter: {interp: step, points: [[0, 1], [0.8, 0]]}
///       throttle: [[0, 0], [1.5, 0.2]]      # linear by default
///
/// Every error names the file and line (docs/scenarios.md lists the
/// limits: one document, no aliases, 16 levels, 256 MiB, no byte-order
/// mark, decimal numbers only).
#ifndef SIDCAR_SCENARIO_H
#define SIDCAR_SCENARIO_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/time_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/// One input: a table of (t, value) points, t strictly increasing; held
/// constant before the first and after the last point.
typedef struct scScenarioInput {
  char *name;      ///< e.g. "starter", "drive.shaker"
  int line;        ///< source line of its key
  scInterp interp;
  size_t n;        ///< number of points, >= 1
  double *t;       ///< [s]
  double *v;       ///< value, in the unit the input's consumer defines
} scScenarioInput;

/// The largest |initial_speed| a scenario or --initial-speed takes [m/s].
#define SC_MAX_INITIAL_SPEED 100.0

typedef struct scScenario {
  char *path;
  double duration;   ///< [s], 0 if not given
  double dt;         ///< [s], 0 if not given
  double erp;        ///< ODE's error reduction (0, 1], 0 if not given
  int duration_line; ///< source line of duration's value, 0 if not given
  int dt_line;       ///< source line of dt's value, 0 if not given
  double slope_pct;  ///< road grade [%] (rise per run x 100), if has_slope
  bool has_slope;    ///< `slope:` given: the run has a ground plane at that
                     ///< grade (the command line's --slope overrides)
  double initial_speed;    ///< vehicle speed at t = 0 [m/s], if
                           ///< has_initial_speed (sc_sim_roll)
  bool has_initial_speed;  ///< `initial_speed:` given (--initial-speed
                           ///< overrides)
  int initial_speed_line;  ///< source line of its value, 0 if not given
  size_t ninput;
  scScenarioInput *input;
} scScenario;

/// Reads a scenario; NULL with "file:line: ..." in err on bad input.
scScenario *sc_scenario_load(const char *path, scError *err);
/// The same from `size` bytes of text in memory (no NUL needed); path
/// names it in messages and becomes the scenario's path.
scScenario *sc_scenario_load_string(const char *text, size_t size,
                                    const char *path, scError *err);
void sc_scenario_free(scScenario *s);

/// The input with this name, or NULL.
const scScenarioInput *sc_scenario_find(const scScenario *s,
                                        const char *name);

/// Value of an input at time t [s], and its slope (NULL allowed; 0 for
/// step interpolation).
double sc_scenario_value(const scScenarioInput *in, double t, double *rate);

#ifdef __cplusplus
}
#endif

#endif
