// sidcar:clutch: a dry friction clutch between the child bodies of two
// hinges on a common axis (scClutch in model.h; docs/clutch.md).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"
#include "sidcar/pose.h"

// The joint's axis in the world at the zero configuration.
static void world_axis(const scLoader *ld, int j, double out[3]) {
  const scJoint *jt = &ld->m->joint[j];
  sc_quat_rotate(ld->pose0[jt->child].q, jt->axis, out);
}

bool sc_ext_clutch(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name",   "joint1",   "joint2",
                                      "mu",     "clamp_force", "radius",
                                      "surfaces", "lock_speed", NULL};
  static const unsigned kHinge =
      SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);
  char ctx[300] = "sidcar:clutch";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:clutch '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->nclutch; ++i) {
    if (strcmp(m->clutch[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:clutch of that name "
                         "already exists (line %d)", ctx, m->clutch[i].line);
    }
  }
  scClutch *c = sc_ld_push(ld, &m->clutch, &m->nclutch, sizeof *c);
  if (!c) {
    free(name);
    return false;
  }
  c->name = name;
  c->line = e->line;
  c->surfaces = 2.0;
  c->lock_speed = 1e-3;
  if (!sc_ext_joint(ld, e, ctx, "joint1", kHinge, "revolute or continuous",
                    &c->joint1) ||
      !sc_ext_joint(ld, e, ctx, "joint2", kHinge, "revolute or continuous",
                    &c->joint2) ||
      !sc_ld_number(ld, e, ctx, "mu", true, &c->mu) ||
      !sc_ld_number(ld, e, ctx, "clamp_force", true, &c->clamp_force) ||
      !sc_ld_number(ld, e, ctx, "radius", true, &c->radius) ||
      !sc_ld_number(ld, e, ctx, "surfaces", false, &c->surfaces) ||
      !sc_ld_number(ld, e, ctx, "lock_speed", false, &c->lock_speed))
    return false;
  if (!(c->mu >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'mu' must be >= 0 (got %g)", ctx,
                       c->mu);
  if (!(c->clamp_force >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'clamp_force' must be >= 0 (got %g "
                       "N)", ctx, c->clamp_force);
  if (!(c->radius > 0.0))
    return sc_ld_error(ld, e->line, "%s: 'radius' must be > 0 (got %g m)",
                       ctx, c->radius);
  if (!(c->surfaces >= 1.0) || c->surfaces != floor(c->surfaces))
    return sc_ld_error(ld, e->line, "%s: 'surfaces' must be a whole number "
                       ">= 1 (got %g)", ctx, c->surfaces);
  if (!(c->lock_speed > 0.0))
    return sc_ld_error(ld, e->line, "%s: 'lock_speed' must be > 0 (got %g "
                       "rad/s)", ctx, c->lock_speed);
  int b1 = sc_ext_body(ld, m->joint[c->joint1].child);
  int b2 = sc_ext_body(ld, m->joint[c->joint2].child);
  if (b1 < 0 || b2 < 0 || b1 == b2)
    return sc_ld_error(ld, e->line, "%s: the children of 'joint1' and "
                       "'joint2' must be two different moving bodies", ctx);
  double a1[3], a2[3];
  world_axis(ld, c->joint1, a1);
  world_axis(ld, c->joint2, a2);
  double cx = a1[1] * a2[2] - a1[2] * a2[1], cy = a1[2] * a2[0] - a1[0] * a2[2],
         cz = a1[0] * a2[1] - a1[1] * a2[0];
  if (sqrt(cx * cx + cy * cy + cz * cz) > 1e-6)
    return sc_ld_error(ld, e->line, "%s: the axes of 'joint1' and 'joint2' "
                       "are not parallel (a clutch needs a common axis)", ctx);
  return true;
}

void sc_ext_clutch_describe(const scModel *m, FILE *out) {
  if (m->nclutch > 0) fprintf(out, "clutches        %d\n", m->nclutch);
  for (int i = 0; i < m->nclutch; ++i)
    fprintf(out, "  clutch '%s' between joints '%s' and '%s': capacity %g "
            "N m\n", m->clutch[i].name, m->joint[m->clutch[i].joint1].name,
            m->joint[m->clutch[i].joint2].name,
            m->clutch[i].surfaces * m->clutch[i].mu *
                m->clutch[i].clamp_force * m->clutch[i].radius);
}
