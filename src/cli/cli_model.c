// Loading the one model a command names (see cli_model.h).
#include "cli_model.h"

#include <stdio.h>

scModel *sc_cli_load_model(const scCommandSpec *spec,
                           const char *package_path) {
  return sc_cli_load_model_set(spec, package_path, NULL, 0);
}

scModel *sc_cli_load_model_set(const scCommandSpec *spec,
                               const char *package_path,
                               const scOverride *ov, int n) {
  if (spec->positional_count != 1) {
    fprintf(stderr, "sidcar %s: give one URDF file (see sidcar %s --help)\n",
            spec->name, spec->name);
    return NULL;
  }
  scLoadOptions opt = {package_path};
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_set(spec->positional[0], &opt, ov, n, &err);
  if (!m) fprintf(stderr, "sidcar %s: %s\n", spec->name, err.message);
  return m;
}
