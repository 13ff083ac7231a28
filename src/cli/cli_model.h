// The model a command works on: one FILE.urdf argument, loaded, with any
// error printed as "sidcar NAME: ..." (the caller then exits 2).
#ifndef SIDCAR_CLI_MODEL_H
#define SIDCAR_CLI_MODEL_H

#include "options.h"
#include "sidcar/model.h"

// NULL (message printed) unless exactly one positional argument was given
// and it loads. Diagnostics are left to the caller.
scModel *sc_cli_load_model(const scCommandSpec *spec,
                           const char *package_path);
/// The same with attributes set over the file's (--set; NULL: none).
scModel *sc_cli_load_model_set(const scCommandSpec *spec,
                               const char *package_path,
                               const scOverride *ov, int n);

#endif
