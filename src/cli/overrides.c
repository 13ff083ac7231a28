// --set NAME=VALUE (see overrides.h).
#include "overrides.h"

#include <string.h>

const char sc_cli_set_help[] =
    "set an attribute over the file's, repeatable: ELEMENT.ATTR=VALUE for "
    "a sidcar: element (mount_engine.z.k=2.4e5: bushing mount_engine, its "
    "z channel, k; engine.idle_speed=90), link:NAME.mass|ixx..izz, "
    "joint:NAME.lower|upper|effort|velocity|damping|friction, any other "
    "by its path of child tags (link:block.inertial.origin.xyz='0 0 "
    "0.1'); checked like the file (docs/run.md)";

bool sc_cli_overrides(const scOptList *sets, scCliOverrides *out,
                      scError *err) {
  out->n = 0;
  for (int i = 0; i < sets->n; ++i) {
    const char *text = sets->v[i];
    const char *eq = strchr(text, '=');
    size_t n = eq ? (size_t)(eq - text) : 0;
    if (!eq || n == 0) {
      sc_error_set(err, "option --set: '%.200s' is not NAME=VALUE (e.g. "
                   "mount_engine.z.k=2.4e5)", text);
      return false;
    }
    if (n >= sizeof out->name[0]) {
      sc_error_set(err, "option --set: the name in '%.60s...' is longer "
                   "than %zu characters", text, sizeof out->name[0] - 1);
      return false;
    }
    memcpy(out->name[i], text, n);
    out->name[i][n] = 0;
    out->ov[i].name = out->name[i];
    out->ov[i].value = eq + 1;
    out->n = i + 1;
  }
  return true;
}
