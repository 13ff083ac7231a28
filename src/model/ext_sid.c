// The SID parameter block (shared by sidcar:sid and a bushing's
// <channel>), and sidcar:sid: SID on a hinge or slider axis.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

const char *const sc_ext_sid_attrs[] = {"k",         "loss", "omega1",
                                        "omega2",    "stiffness", "ks",
                                        "scheme",    "states",    NULL};

static bool nonneg(scLoader *ld, const scXmlElem *e, const char *ctx,
                   const char *attr, double v) {
  if (v >= 0.0) return true;
  return sc_ld_error(ld, e->line, "%s: '%s' must be >= 0 (got %g)", ctx, attr,
                     v);
}

static bool parse_stop(scLoader *ld, const scXmlElem *s, const char *ctx,
                       scCurve *c) {
  char sub[400];
  snprintf(sub, sizeof sub, "%s: <stop>", ctx);
  static const char *const attrs[] = {"side", "gap", "coef", "exp", NULL};
  static const char *const sides[] = {"compression", "rebound", NULL};
  if (!sc_ld_known_attrs(ld, s, sub, attrs, NULL) ||
      !sc_ld_known_children(ld, s, sub, NULL))
    return false;
  int side = -1;
  if (!sc_ld_choice(ld, s, sub, "side", sides, true, &side)) return false;
  scStop *stop = side == 0 ? &c->compression : &c->rebound;
  if (stop->enabled)
    return sc_ld_error(ld, s->line, "%s: a second <stop side='%s'> (at most "
                       "one per side)", ctx, sides[side]);
  double gap = 0.0, coef = 0.0, ex = 2.0;
  if (!sc_ld_number(ld, s, sub, "gap", true, &gap) ||
      !sc_ld_number(ld, s, sub, "coef", true, &coef) ||
      !sc_ld_number(ld, s, sub, "exp", false, &ex) ||
      !nonneg(ld, s, sub, "coef", coef))
    return false;
  if (!(ex >= 1.0))
    return sc_ld_error(ld, s->line, "%s: 'exp' must be >= 1 (got %g)", sub,
                       ex);
  stop->enabled = true;
  stop->gap = gap;
  stop->coef = coef;
  stop->exponent = ex;
  return true;
}

static bool parse_table(scLoader *ld, const scXmlElem *t, const char *ctx,
                        scCurve *c) {
  char sub[400];
  snprintf(sub, sizeof sub, "%s: <table>", ctx);
  if (!sc_ld_known_attrs(ld, t, sub, NULL, NULL) ||
      !sc_ld_known_children(ld, t, sub, NULL))
    return false;
  double *v = NULL;
  int n = 0;
  if (!sc_ld_number_list(ld, t, sub, "points", t->text, &v, &n))
    return false;
  bool ok = true;
  if (n % 2 != 0)
    ok = sc_ld_error(ld, t->line, "%s: %d numbers; expected pairs 'x1 f1 x2 "
                     "f2 ...'", sub, n);
  else if (n < 4)
    ok = sc_ld_error(ld, t->line, "%s: needs at least 2 points (x f pairs), "
                     "got %d", sub, n / 2);
  int np = n / 2;
  double *x = NULL, *f = NULL;
  if (ok) {
    x = malloc((size_t)np * sizeof *x);
    f = malloc((size_t)np * sizeof *f);
    if (!x || !f) ok = sc_ld_oom(ld);
  }
  for (int i = 0; ok && i < np; ++i) {
    x[i] = v[2 * i];
    f[i] = v[2 * i + 1];
    if (i > 0 && !(x[i] > x[i - 1]))
      ok = sc_ld_error(ld, t->line, "%s: x must increase strictly: point %d "
                       "has x = %g after x = %g", sub, i + 1, x[i], x[i - 1]);
  }
  scError e2 = {{0}};
  if (ok && !sc_curve_table(c, x, f, (size_t)np, &e2))
    ok = sc_ld_error(ld, t->line, "%s: %s", sub, e2.message);
  free(v);
  free(x);
  free(f);
  return ok;
}

bool sc_ext_sid_block(scLoader *ld, const scXmlElem *e, const char *ctx,
                      scSidParams *p) {
  *p = sc_sid_default(0.0, 0.0, 0.0);
  static const char *const kids[] = {"stop", "table?", NULL};
  if (!sc_ld_known_children(ld, e, ctx, kids)) return false;
  const scXmlElem *table = sc_xml_child(e, "table");
  const scXmlElem *stop = sc_xml_child(e, "stop");
  bool has_k = sc_xml_attr(e, "k") != NULL;
  if (table && has_k)
    return sc_ld_error(ld, e->line, "%s: 'k' and <table> exclude each other "
                       "(the table is the whole backbone)", ctx);
  if (table && stop)
    return sc_ld_error(ld, stop->line, "%s: <stop> cannot be used with "
                       "<table> (put the stop into the table)", ctx);
  if (!table && !has_k)
    return sc_ld_error(ld, e->line, "%s: missing attribute 'k' (or a "
                       "<table> child)", ctx);
  // Syntax here (numbers, names, which attributes go together); defaults
  // and value checks are the SID layer's (sid.h).
  p->omega2 = SC_SID_UNSET;
  int s = SC_SID_SECANT, sch = SC_SID_EXACT;
  if (!sc_ld_number(ld, e, ctx, "loss", true, &p->loss) ||
      !sc_ld_number(ld, e, ctx, "omega1", true, &p->omega1) ||
      !sc_ld_number(ld, e, ctx, "omega2", false, &p->omega2) ||
      !sc_ld_choice(ld, e, ctx, "stiffness", sc_sid_stiffness_names, false,
                    &s) ||
      !sc_ld_choice(ld, e, ctx, "scheme", sc_sid_scheme_names, false, &sch))
    return false;
  p->stiffness = (scSidStiffness)s;
  p->scheme = (scSidScheme)sch;
  if (sc_xml_attr(e, "states")) {
    double n = 0.0;
    if (!sc_ld_number(ld, e, ctx, "states", true, &n)) return false;
    if (p->scheme != SC_SID_LADDER)
      return sc_ld_error(ld, e->line, "%s: 'states' needs scheme=\"ladder\"",
                         ctx);
    if (n != floor(n) || n < 1 || n > SC_SID_LADDER_MAX)
      return sc_ld_error(ld, e->line, "%s: 'states' must be a whole number "
                         "1..%d (got %g)", ctx, SC_SID_LADDER_MAX, n);
    p->states = (int)n;
  }
  bool has_ks = sc_xml_attr(e, "ks") != NULL;
  if ((p->stiffness == SC_SID_FIXED) != has_ks)
    return sc_ld_error(ld, e->line, has_ks ? "%s: 'ks' needs "
                       "stiffness=\"fixed\"" : "%s: stiffness=\"fixed\" needs "
                       "'ks'", ctx);
  if (has_ks && !sc_ld_number(ld, e, ctx, "ks", true, &p->fixed_ks))
    return false;
  if (table) {
    if (!parse_table(ld, table, ctx, &p->curve)) return false;
  } else {
    double k = 0.0;
    if (!sc_ld_number(ld, e, ctx, "k", true, &k)) return false;
    p->curve = sc_curve_linear(k);
    for (const scXmlElem *st = stop; st; st = sc_xml_next(e, st, "stop"))
      if (!parse_stop(ld, st, ctx, &p->curve)) return false;
  }
  sc_sid_fill_defaults(p);
  scError e2 = {{0}};
  if (!sc_sid_validate_as(p, "'", "'", &e2))
    return sc_ld_error(ld, e->line, "%s: %s", ctx, e2.message);
  // The secant |spl(x) - spl(0)| / x takes spl(0) as the unloaded state: a
  // stop engaged at x = 0 (a negative gap: a top-out holding a spring's
  // preload) puts its force into every k_s (8x k on a car's strut).
  double f0 = sc_curve_force_at_zero(&p->curve);
  // (A table off the origin is measured from spl(0) on purpose: no word.)
  if (p->stiffness == SC_SID_SECANT && p->loss > 0.0 && f0 != 0.0 &&
      p->curve.kind != SC_CURVE_TABLE &&
      !sc_ld_warn(ld, e->line, false, "%s: the backbone is %g at x = 0 (a "
                  "stop engaged there): the secant damping stiffness "
                  "|spl(x) - spl(0)| / x counts it; stiffness=\"tangent\" "
                  "(or \"fixed\") damps with the spring's own rate",
                  ctx, f0))
    return false;
  return true;
}

bool sc_ext_sid_copy(scLoader *ld, const scSidParams *from, scSidParams *to) {
  *to = *from;
  if (from->curve.kind != SC_CURVE_TABLE) return true;
  to->curve = sc_curve_linear(0.0);
  scError e2 = {{0}};
  if (!sc_curve_table(&to->curve, from->curve.x, from->curve.f,
                      from->curve.count, &e2))
    return sc_ld_oom(ld);
  return true;
}

bool sc_ext_sid(scLoader *ld, const scXmlElem *e) {
  static const char *const attrs[] = {"joint", "name", "offset", NULL};
  char ctx[300] = "sidcar:sid";
  const char *jn = sc_xml_attr(e, "joint");
  const char *name = sc_xml_attr(e, "name");
  if (jn && name && strcmp(name, jn) != 0)
    snprintf(ctx, sizeof ctx, "joint '%.80s': sidcar:sid '%.80s'", jn, name);
  else if (jn)
    snprintf(ctx, sizeof ctx, "joint '%.80s': sidcar:sid", jn);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, sc_ext_sid_attrs)) return false;
  int j = -1;
  unsigned types = SC_TYPE_BIT(SC_JOINT_REVOLUTE) |
                   SC_TYPE_BIT(SC_JOINT_CONTINUOUS) |
                   SC_TYPE_BIT(SC_JOINT_PRISMATIC);
  if (!sc_ext_joint(ld, e, ctx, "joint", types,
                    "revolute, continuous or prismatic", &j))
    return false;
  scModel *m = ld->m;
  if (m->joint[j].sid >= 0)
    return sc_ld_error(ld, e->line, "%s: the joint already has a sidcar:sid "
                       "(line %d)", ctx, m->sid[m->joint[j].sid].line);
  double offset = 0.0;
  if (!sc_ld_number(ld, e, ctx, "offset", false, &offset)) return false;
  char *nm = NULL;
  if (!sc_ext_name(ld, e, ctx, jn, &nm)) return false;
  for (int i = 0; i < m->nsid; ++i) {
    if (strcmp(m->sid[i].name, nm) == 0) {
      free(nm);
      return sc_ld_error(ld, e->line, "%s: a sidcar:sid named '%.80s' "
                         "already exists (line %d)", ctx, m->sid[i].name,
                         m->sid[i].line);
    }
  }
  scJointSid *s = sc_ld_push(ld, &m->sid, &m->nsid, sizeof *s);
  if (!s) {
    free(nm);
    return false;
  }
  s->name = nm;
  s->line = e->line;
  s->joint = j;
  s->offset = offset;
  s->params.curve = sc_curve_linear(0.0);
  if (!sc_ext_sid_block(ld, e, ctx, &s->params)) return false;
  m->joint[j].sid = m->nsid - 1;
  return true;
}

// "k 1e+05 N/m", "table of 5 points", with the stops, loss, rates.
void sc_ext_sid_describe_params(FILE *out, const scSidParams *p,
                                bool rotational) {
  const char *unit = rotational ? "N m/rad" : "N/m";
  if (p->curve.kind == SC_CURVE_TABLE)
    fprintf(out, "table of %zu points", p->curve.count);
  else
    fprintf(out, "k %g %s", p->curve.k, unit);
  if (p->curve.kind == SC_CURVE_LINEAR) {
    const scStop *s[2] = {&p->curve.compression, &p->curve.rebound};
    for (int i = 0; i < 2; ++i)
      if (s[i]->enabled)
        fprintf(out, ", %s stop gap %g coef %g exp %g",
                i ? "rebound" : "compression", s[i]->gap, s[i]->coef,
                s[i]->exponent);
  }
  fprintf(out, ", loss %g, omega1 %g 1/s, omega2 %g 1/s, %s stiffness",
          p->loss, p->omega1, p->omega2, sc_sid_stiffness_name(p->stiffness));
  if (p->stiffness == SC_SID_FIXED) fprintf(out, " %g %s", p->fixed_ks, unit);
  fprintf(out, ", %s scheme", sc_sid_scheme_name(p->scheme));
  if (p->scheme == SC_SID_LADDER) fprintf(out, " of %d states", p->states);
  fputc('\n', out);
}

void sc_ext_sid_describe(const scModel *m, FILE *out) {
  fprintf(out, "sid elements    %d on joints, %d bushings (%d channels)\n",
          m->nsid, m->nbushing, 6 * m->nbushing);
  for (int i = 0; i < m->nsid; ++i) {
    const scJointSid *s = &m->sid[i];
    const scJoint *J = &m->joint[s->joint];
    fprintf(out, "  sid '%s' on %s joint '%s': ", s->name,
            sc_joint_type_names[J->type], J->name);
    sc_ext_sid_describe_params(out, &s->params, J->type != SC_JOINT_PRISMATIC);
  }
}
