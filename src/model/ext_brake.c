// sidcar:brake: a friction brake on a hinge, between the joint's parent
// (a knuckle, or the world) and its child (scBrake in model.h).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

bool sc_ext_brake(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "joint", "torque_max",
                                      "lock_speed", NULL};
  static const unsigned kHinge =
      SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);
  char ctx[300] = "sidcar:brake";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:brake '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->nbrake; ++i) {
    if (strcmp(m->brake[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:brake of that name "
                         "already exists (line %d)", ctx, m->brake[i].line);
    }
  }
  scBrake *b = sc_ld_push(ld, &m->brake, &m->nbrake, sizeof *b);
  if (!b) {
    free(name);
    return false;
  }
  b->name = name;
  b->line = e->line;
  b->lock_speed = 1e-3;
  if (!sc_ext_joint(ld, e, ctx, "joint", kHinge, "revolute or continuous",
                    &b->joint) ||
      !sc_ld_number(ld, e, ctx, "torque_max", true, &b->torque_max) ||
      !sc_ld_number(ld, e, ctx, "lock_speed", false, &b->lock_speed))
    return false;
  if (!(b->torque_max >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'torque_max' must be >= 0 (got %g "
                       "N m)", ctx, b->torque_max);
  if (!(b->lock_speed > 0.0))
    return sc_ld_error(ld, e->line, "%s: 'lock_speed' must be > 0 (got %g "
                       "rad/s)", ctx, b->lock_speed);
  const scJoint *j = &m->joint[b->joint];
  if (sc_ext_body(ld, j->child) < 0)
    return sc_ld_error(ld, e->line, "%s: joint '%s': its child is fixed to "
                       "the world (nothing to brake)", ctx, j->name);
  return true;
}

void sc_ext_brake_describe(const scModel *m, FILE *out) {
  if (m->nbrake > 0) fprintf(out, "brakes          %d\n", m->nbrake);
  for (int i = 0; i < m->nbrake; ++i)
    fprintf(out, "  brake '%s' on joint '%s': up to %g N m\n",
            m->brake[i].name, m->joint[m->brake[i].joint].name,
            m->brake[i].torque_max);
}
