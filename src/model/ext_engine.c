// sidcar:engine: a reciprocating engine on a crank-and-pistons mechanism
// (scEngineDef; the pressure model is the engine layer, engine.h). Every
// parameter is an attribute with the default of sc_engine_default.
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

typedef struct EngineAttr {
  const char *name;
  size_t offset; // of a double in scEngineParams
} EngineAttr;

#define A(field) {#field, offsetof(scEngineParams, field)}
static const EngineAttr kAttr[] = {
    A(bore),           A(stroke),          A(conrod),
    A(compression_ratio), A(poly_n),       A(p_ambient),
    A(p_exhaust),      A(p_manifold_idle), A(t_manifold),
    A(vol_eff),        A(afr),             A(lhv),
    A(comb_eff),       A(wiebe_start),     A(wiebe_duration),
    A(wiebe_a),        A(wiebe_m),         A(firing_speed),
    A(fmep0),          A(fmep1),           A(fmep2),
    A(friction_smooth), A(starter_stall),  A(starter_free_speed),
    A(starter_ratio),  A(idle_speed),      A(gov_kp),
    A(gov_ki),         A(gov_fuel_max),
};
#undef A
enum { kAttrCount = sizeof kAttr / sizeof kAttr[0] };

static bool read_joint_list(scLoader *ld, const scXmlElem *e, const char *ctx,
                            scEngineDef *d) {
  const char *v = sc_xml_attr(e, "pistons");
  if (!v)
    return sc_ld_error(ld, e->line, "%s: missing attribute 'pistons' (the "
                       "prismatic joints of cylinders 1, 2, ...)", ctx);
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", v);
  d->npiston = 0;
  for (char *tok = strtok(buf, " \t\r\n"); tok; tok = strtok(NULL, " \t\r\n")) {
    if (d->npiston == SC_ENGINE_MAX_CYL)
      return sc_ld_error(ld, e->line, "%s: 'pistons': more than %d "
                         "cylinders", ctx, SC_ENGINE_MAX_CYL);
    int j = sc_names_find(&ld->joint_ix, tok);
    if (j < 0)
      return sc_ld_error(ld, e->line, "%s: 'pistons': unknown joint '%.80s'",
                         ctx, tok);
    if (ld->m->joint[j].type != SC_JOINT_PRISMATIC)
      return sc_ld_error(ld, e->line, "%s: 'pistons': joint '%.80s' is %s; "
                         "it must be prismatic", ctx, tok,
                         sc_joint_type_names[ld->m->joint[j].type]);
    for (int k = 0; k < d->npiston; ++k)
      if (d->piston[k] == j)
        return sc_ld_error(ld, e->line, "%s: 'pistons': joint '%.80s' is "
                           "listed twice", ctx, tok);
    d->piston[d->npiston++] = j;
  }
  if (d->npiston == 0)
    return sc_ld_error(ld, e->line, "%s: 'pistons' is empty", ctx);
  return true;
}

static bool read_firing_order(scLoader *ld, const scXmlElem *e,
                              const char *ctx, scEngineParams *p) {
  const char *v = sc_xml_attr(e, "firing_order");
  if (!v) {
    if (p->ncyl != 4) {
      for (int k = 0; k < p->ncyl; ++k) p->firing_order[k] = k + 1;
    }
    return true;
  }
  double *num = NULL;
  int n = 0;
  if (!sc_ld_number_list(ld, e, ctx, "'firing_order'", v, &num, &n))
    return false;
  bool ok = (n == p->ncyl);
  for (int k = 0; ok && k < n; ++k) {
    if (num[k] != floor(num[k]) || num[k] < 1 || num[k] > p->ncyl) ok = false;
    else p->firing_order[k] = (int)num[k];
  }
  free(num);
  if (!ok)
    return sc_ld_error(ld, e->line, "%s: 'firing_order' must list the "
                       "cylinders 1..%d, one each", ctx, p->ncyl);
  return true;
}

bool sc_ext_engine(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "crank", "pistons",
                                      "firing_order", NULL};
  const char *names[kAttrCount + 1];
  for (int i = 0; i < kAttrCount; ++i) names[i] = kAttr[i].name;
  names[kAttrCount] = NULL;
  char ctx[300] = "sidcar:engine";
  const char *en = sc_xml_attr(e, "name");
  if (en) snprintf(ctx, sizeof ctx, "sidcar:engine '%.80s'", en);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, names) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, "engine", &name)) return false;
  for (int i = 0; i < m->nengine; ++i) {
    if (strcmp(m->engine[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:engine of that name "
                         "already exists (line %d)", ctx, m->engine[i].line);
    }
  }
  scEngineDef *d = sc_ld_push(ld, &m->engine, &m->nengine, sizeof *d);
  if (!d) {
    free(name);
    return false;
  }
  d->name = name;
  d->line = e->line;
  static const unsigned kHinge =
      SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);
  if (!sc_ext_joint(ld, e, ctx, "crank", kHinge, "revolute or continuous",
                    &d->crank) ||
      !read_joint_list(ld, e, ctx, d))
    return false;
  d->params = sc_engine_default();
  d->params.ncyl = d->npiston;
  for (int i = 0; i < kAttrCount; ++i) {
    double *f = (double *)((char *)&d->params + kAttr[i].offset);
    if (!sc_ld_number(ld, e, ctx, kAttr[i].name, false, f)) return false;
  }
  if (!read_firing_order(ld, e, ctx, &d->params)) return false;
  const char *why = "";
  scEngine *chk = malloc(sizeof *chk);
  if (!chk) return sc_ld_oom(ld);
  bool ok = sc_engine_init(chk, &d->params, &why);
  free(chk);
  if (!ok) return sc_ld_error(ld, e->line, "%s: %s", ctx, why);
  // Pistons slide in the body the crank turns in (the block).
  int block = sc_ext_body(ld, m->joint[d->crank].parent);
  for (int k = 0; k < d->npiston; ++k) {
    int pb = sc_ext_body(ld, m->joint[d->piston[k]].parent);
    if (pb != block)
      return sc_ld_error(ld, e->line, "%s: piston joint '%s' is not in the "
                         "body the crank '%s' turns in", ctx,
                         m->joint[d->piston[k]].name,
                         m->joint[d->crank].name);
  }
  return true;
}

void sc_ext_engine_describe(const scModel *m, FILE *out) {
  if (m->nengine > 0) fprintf(out, "engines         %d\n", m->nengine);
  for (int i = 0; i < m->nengine; ++i)
    fprintf(out, "  engine '%s': crank '%s', %d cylinders\n",
            m->engine[i].name, m->joint[m->engine[i].crank].name,
            m->engine[i].npiston);
}
