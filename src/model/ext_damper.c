// sidcar:damper: a shock absorber on a slider or hinge axis (scDamper in
// model.h), its force-velocity curve from `curve="v:F ..."` or `c`.
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

// One "v:F" token of the curve into v, f.
static bool parse_point(scLoader *ld, const scXmlElem *e, const char *ctx,
                        const char *tok, int k, double *v, double *f) {
  const char *colon = strchr(tok, ':');
  char left[64];
  const char *why = "is not v:F";
  size_t n = colon ? (size_t)(colon - tok) : 0;
  if (colon && n < sizeof left && !strchr(colon + 1, ':')) {
    memcpy(left, tok, n);
    left[n] = 0;
    if (sc_parse_number(left, SC_SYNTAX_SIDCAR, v, &why) &&
        sc_parse_number(colon + 1, SC_SYNTAX_SIDCAR, f, &why))
      return true;
  }
  return sc_ld_error(ld, e->line, "%s: 'curve': point %d '%.40s' %s", ctx, k,
                     tok, why);
}

// curve="v1:F1 v2:F2 ...": v strictly increasing, F non-decreasing, through
// 0:0; a monotone cubic table (linear beyond the ends).
static bool parse_curve(scLoader *ld, const scXmlElem *e, const char *ctx,
                        const char *text, scCurve *c) {
  int cap = 8, n = 0;
  double *v = malloc((size_t)cap * sizeof *v), *f = malloc((size_t)cap * sizeof *f);
  bool ok = v && f ? true : sc_ld_oom(ld);
  const char *p = text;
  while (ok) {
    while (isspace((unsigned char)*p)) ++p;
    if (!*p) break;
    char tok[128];
    size_t len = strcspn(p, " \t\r\n\f\v");
    snprintf(tok, sizeof tok, "%.*s", (int)(len < 127 ? len : 127), p);
    p += len;
    if (len > 127) {
      ok = sc_ld_error(ld, e->line, "%s: 'curve': point %d '%.40s...' is "
                       "too long", ctx, n + 1, tok);
      break;
    }
    if (n == cap) {
      cap *= 2;
      double *v2 = realloc(v, (size_t)cap * sizeof *v);
      if (v2) v = v2;
      double *f2 = realloc(f, (size_t)cap * sizeof *f);
      if (f2) f = f2;
      if (!v2 || !f2) {
        ok = sc_ld_oom(ld);
        break;
      }
    }
    ok = parse_point(ld, e, ctx, tok, n + 1, &v[n], &f[n]);
    if (ok && n > 0 && !(v[n] > v[n - 1]))
      ok = sc_ld_error(ld, e->line, "%s: 'curve': v must increase strictly: "
                       "point %d has v = %g after %g", ctx, n + 1, v[n],
                       v[n - 1]);
    if (ok && n > 0 && f[n] < f[n - 1])
      ok = sc_ld_error(ld, e->line, "%s: 'curve': F must not decrease (a "
                       "damper only dissipates): point %d has F = %g after "
                       "%g", ctx, n + 1, f[n], f[n - 1]);
    ++n;
  }
  if (ok && n < 2)
    ok = sc_ld_error(ld, e->line, "%s: 'curve' needs at least 2 points v:F, "
                     "got %d", ctx, n);
  bool zero = false;
  for (int i = 0; ok && i < n; ++i) zero |= v[i] == 0.0 && f[i] == 0.0;
  if (ok && !zero)
    ok = sc_ld_error(ld, e->line, "%s: 'curve' must pass through 0:0 (give "
                     "the point 0:0)", ctx);
  scError e2 = {{0}};
  if (ok && !sc_curve_table(c, v, f, (size_t)n, &e2))
    ok = sc_ld_error(ld, e->line, "%s: 'curve': %s", ctx, e2.message);
  free(v);
  free(f);
  return ok;
}

bool sc_ext_damper(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "joint", "curve", "c", NULL};
  static const unsigned kTypes = SC_TYPE_BIT(SC_JOINT_REVOLUTE) |
                                 SC_TYPE_BIT(SC_JOINT_CONTINUOUS) |
                                 SC_TYPE_BIT(SC_JOINT_PRISMATIC);
  char ctx[300] = "sidcar:damper";
  const char *n = sc_xml_attr(e, "name"), *jn = sc_xml_attr(e, "joint");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:damper '%.80s'", n);
  else if (jn) snprintf(ctx, sizeof ctx, "joint '%.80s': sidcar:damper", jn);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  int joint = -1;
  if (!sc_ext_joint(ld, e, ctx, "joint", kTypes,
                    "revolute, continuous or prismatic", &joint))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, m->joint[joint].name, &name)) return false;
  for (int i = 0; i < m->ndamper; ++i) {
    if (strcmp(m->damper[i].name, name) == 0) {
      int line = m->damper[i].line;
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:damper of that name "
                         "already exists (line %d)", ctx, line);
    }
  }
  scDamper *d = sc_ld_push(ld, &m->damper, &m->ndamper, sizeof *d);
  if (!d) {
    free(name);
    return false;
  }
  d->name = name;
  d->line = e->line;
  d->joint = joint;
  d->curve = sc_curve_linear(0.0);
  const char *curve = sc_xml_attr(e, "curve");
  bool has_c = sc_xml_attr(e, "c") != NULL;
  if (curve && has_c)
    return sc_ld_error(ld, e->line, "%s: 'curve' and 'c' exclude each other",
                       ctx);
  if (!curve && !has_c)
    return sc_ld_error(ld, e->line, "%s: missing attribute 'curve' (v:F "
                       "points) or 'c' (linear)", ctx);
  if (curve) return parse_curve(ld, e, ctx, curve, &d->curve);
  double c = 0.0;
  if (!sc_ld_number(ld, e, ctx, "c", true, &c)) return false;
  if (!(c >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'c' must be >= 0 (got %g)", ctx, c);
  d->curve = sc_curve_linear(c);
  return true;
}

void sc_ext_damper_describe(const scModel *m, FILE *out) {
  if (m->ndamper > 0) fprintf(out, "dampers         %d\n", m->ndamper);
  for (int i = 0; i < m->ndamper; ++i) {
    const scCurve *c = &m->damper[i].curve;
    bool slide = m->joint[m->damper[i].joint].type == SC_JOINT_PRISMATIC;
    if (c->kind == SC_CURVE_LINEAR)
      fprintf(out, "  damper '%s' on joint '%s': linear, c %g %s\n",
              m->damper[i].name, m->joint[m->damper[i].joint].name, c->k,
              slide ? "N s/m" : "N m s/rad");
    else
      fprintf(out, "  damper '%s' on joint '%s': curve of %zu points\n",
              m->damper[i].name, m->joint[m->damper[i].joint].name, c->count);
  }
}
