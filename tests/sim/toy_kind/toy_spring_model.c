// The toy kind's model file: <sidcar:toy_spring name= joint= k=> parsed
// into a ToySpringDef, with the loader's checks and file:line messages
// (sidcar/model_ext.h).
#include <stdlib.h>

#include "toy_spring.h"

static bool parse(scExtElement *e, void **data) {
  static const char *const attrs[] = {"name", "joint", "k", NULL};
  ToySpringDef *d = calloc(1, sizeof *d);
  *data = d;
  if (!d) return sc_ext_fail(e, "out of memory");
  const char *name = sc_ext_attr(e, "name");
  if (!sc_ext_check_attrs(e, attrs) || !sc_ext_joint_attr(e, "joint", &d->joint) ||
      !sc_ext_number(e, "k", true, &d->k))
    return false;
  if (!name) return sc_ext_fail(e, "missing attribute 'name'");
  if (!(d->k > 0.0)) return sc_ext_fail(e, "'k' must be > 0 (got %g)", d->k);
  snprintf(d->name, sizeof d->name, "%s", name);
  return true;
}

bool toy_spring_register_model(void) {
  return sc_model_register_ext("sidcar:toy_spring", parse, free);
}
