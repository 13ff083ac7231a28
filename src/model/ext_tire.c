// sidcar:tire: a slip-based tire on a wheel hinge (scTire in model.h; the
// law in sidcar/tire_law.h, explained in docs/tire.md).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

bool sc_ext_tire(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {
      "name",    "joint",   "radius",  "kz",      "cz",      "mu",
      "cx",      "cy",      "shape_x", "shape_y", "curv_x",  "curv_y",
      "sigma_x", "sigma_y", "damping_x", "rolling", "v_roll", NULL};
  static const unsigned kHinge =
      SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);
  char ctx[300] = "sidcar:tire";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:tire '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  int joint = -1;
  if (!sc_ext_joint(ld, e, ctx, "joint", kHinge, "revolute or continuous",
                    &joint))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, m->joint[joint].name, &name)) return false;
  for (int i = 0; i < m->ntire; ++i) {
    if (strcmp(m->tire[i].name, name) == 0 || m->tire[i].joint == joint) {
      int line = m->tire[i].line;
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:tire of that name or on "
                         "that joint already exists (line %d)", ctx, line);
    }
  }
  scTire *t = sc_ld_push(ld, &m->tire, &m->ntire, sizeof *t);
  if (!t) {
    free(name);
    return false;
  }
  t->name = name;
  t->line = e->line;
  t->joint = joint;
  scTireParams *p = &t->params;
  *p = sc_tire_default_params();
  if (!sc_ld_number(ld, e, ctx, "radius", true, &p->radius)) return false;
  struct {
    const char *attr;
    double *dst;
  } opt[] = {{"kz", &p->kz},           {"cz", &p->cz},
             {"mu", &p->mu},           {"cx", &p->cx},
             {"cy", &p->cy},           {"shape_x", &p->shape_x},
             {"shape_y", &p->shape_y}, {"curv_x", &p->curv_x},
             {"curv_y", &p->curv_y},   {"sigma_x", &p->sigma_x},
             {"sigma_y", &p->sigma_y}, {"damping_x", &p->damping_x},
             {"rolling", &p->rolling}, {"v_roll", &p->v_roll}};
  for (size_t i = 0; i < sizeof opt / sizeof opt[0]; ++i)
    if (!sc_ld_number(ld, e, ctx, opt[i].attr, false, opt[i].dst))
      return false;
  const char *bad = sc_tire_validate(p);
  if (*bad) return sc_ld_error(ld, e->line, "%s: %s", ctx, bad);
  if (sc_ext_body(ld, m->joint[joint].child) < 0)
    return sc_ld_error(ld, e->line, "%s: the wheel (joint '%s''s child) is "
                       "fixed to the world", ctx, m->joint[joint].name);
  return true;
}

void sc_ext_tire_describe(const scModel *m, FILE *out) {
  if (m->ntire > 0) fprintf(out, "tires           %d\n", m->ntire);
  for (int i = 0; i < m->ntire; ++i)
    fprintf(out, "  tire '%s' on joint '%s': radius %g m, kz %g N/m, mu %g\n",
            m->tire[i].name, m->joint[m->tire[i].joint].name,
            m->tire[i].params.radius, m->tire[i].params.kz,
            m->tire[i].params.mu);
}
