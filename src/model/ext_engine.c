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

// The body a joint's child link belongs to.
static int child_body(const scModel *m, int j) {
  return m->link[m->joint[j].child].body;
}

// model="reduced": for each cylinder the piston (the bore's child), the
// loop that pins it to a con-rod and the con-rod's crank-pin hinge on the
// crankshaft; piston and con-rod are then marked reduced (scBody).
// Nothing else may hang on them: the engine gives their motion.
static bool resolve_reduced(scLoader *ld, const scXmlElem *e, const char *ctx,
                            scEngineDef *d) {
  scModel *m = ld->m;
  int crank_body = child_body(m, d->crank);
  for (int c = 0; c < d->npiston; ++c) {
    const scJoint *bore = &m->joint[d->piston[c]];
    int pb = child_body(m, d->piston[c]);
    int loop = -1, rb = -1;
    for (int i = 0; i < m->nloop; ++i) {
      const scLoopJoint *lp = &m->loop[i];
      if (lp->link1 < 0 || lp->link2 < 0) continue;
      int b1 = m->link[lp->link1].body, b2 = m->link[lp->link2].body;
      if (b1 != pb && b2 != pb) continue;
      if (loop >= 0)
        return sc_ld_error(ld, e->line, "%s: model=\"reduced\": piston "
                           "'%s' is in two sidcar:loop (%s, %s); it must be "
                           "pinned to one con-rod", ctx,
                           m->link[bore->child].name, m->loop[loop].name,
                           lp->name);
      loop = i;
      rb = b1 == pb ? b2 : b1;
    }
    if (loop < 0)
      return sc_ld_error(ld, e->line, "%s: model=\"reduced\": no "
                         "sidcar:loop (before this element) pins piston '%s' "
                         "to a con-rod", ctx, m->link[bore->child].name);
    int rj = m->body[rb].parent_joint;
    if (rj < 0 ||
        (m->joint[rj].type != SC_JOINT_REVOLUTE &&
         m->joint[rj].type != SC_JOINT_CONTINUOUS) ||
        m->link[m->joint[rj].parent].body != crank_body)
      return sc_ld_error(ld, e->line, "%s: model=\"reduced\": the con-rod "
                         "'%s' (loop '%s') does not turn on a crank pin: its "
                         "joint must be a hinge on the crank '%s''s child",
                         ctx, m->link[m->body[rb].root_link].name,
                         m->loop[loop].name, m->joint[d->crank].name);
    if (m->loop[loop].type != SC_LOOP_REVOLUTE &&
        m->loop[loop].type != SC_LOOP_SPHERICAL)
      return sc_ld_error(ld, e->line, "%s: model=\"reduced\": loop '%s' "
                         "is not revolute or spherical, as a piston pin is",
                         ctx, m->loop[loop].name);
    d->rod_joint[c] = rj;
    d->pin_loop[c] = loop;
    m->body[pb].reduced = m->body[rb].reduced = true;
  }
  // Nothing hangs on a reduced part: no joint has its parent in one.
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *J = &m->joint[j];
    if (m->body[m->link[J->parent].body].reduced &&
        !m->body[child_body(m, j)].reduced)
      return sc_ld_error(ld, e->line, "%s: model=\"reduced\": joint '%s' "
                         "hangs on the piston or con-rod '%s'; nothing may "
                         "(their motion is the crank angle's)", ctx, J->name,
                         m->link[J->parent].name);
  }
  return true;
}

static bool read_model(scLoader *ld, const scXmlElem *e, const char *ctx,
                       scEngineDef *d) {
  const char *v = sc_xml_attr(e, "model");
  if (!v || strcmp(v, "multibody") == 0) return true;
  if (strcmp(v, "reduced") != 0)
    return sc_ld_error(ld, e->line, "%s: 'model' is '%.40s'; it must be "
                       "'multibody' (the mechanism in ODE) or 'reduced' "
                       "(pistons and con-rods as reduced coordinates)", ctx,
                       v);
  d->reduced = true;
  return resolve_reduced(ld, e, ctx, d);
}

bool sc_ext_engine(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "crank", "pistons",
                                      "firing_order", "model", NULL};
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
  return read_model(ld, e, ctx, d);
}

void sc_ext_engine_describe(const scModel *m, FILE *out) {
  if (m->nengine > 0) fprintf(out, "engines         %d\n", m->nengine);
  for (int i = 0; i < m->nengine; ++i)
    fprintf(out, "  engine '%s': crank '%s', %d cylinders, model %s\n",
            m->engine[i].name, m->joint[m->engine[i].crank].name,
            m->engine[i].npiston,
            m->engine[i].reduced
                ? "reduced (pistons and con-rods: reduced coordinates of "
                  "the crank angle)"
                : "multibody (pistons and con-rods: ODE bodies)");
}
