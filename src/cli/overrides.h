// --set NAME=VALUE on the command line (run, check): the attributes set
// over the model file's (scOverride, sidcar/model.h; docs/run.md).
#ifndef SIDCAR_CLI_OVERRIDES_H
#define SIDCAR_CLI_OVERRIDES_H

#include <stdbool.h>

#include "options.h"
#include "sidcar/model.h"

typedef struct scCliOverrides {
  int n;
  scOverride ov[SC_MAX_REPEATS];
  char name[SC_MAX_REPEATS][256]; // ov[i].name; the value is argv's
} scCliOverrides;

/// The option's help line, one text for every command that takes --set.
extern const char sc_cli_set_help[];

/// Splits each NAME=VALUE of `sets` into out; false with "option --set:
/// 'TEXT' is not NAME=VALUE" in err.
bool sc_cli_overrides(const scOptList *sets, scCliOverrides *out,
                      scError *err);

#endif
