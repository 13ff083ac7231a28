// The fit's parameters (fit.h): the list for a backbone, the element
// they make, and their maps to the unconstrained u the solver moves.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"

const char *const sc_fit_backbone_names[] = {"linear", "stop", "stops",
                                             "table", NULL};

int sc_fit_param_index(const scFitParam *p, int n, const char *name) {
  for (int i = 0; i < n; ++i)
    if (strcmp(p[i].name, name) == 0) return i;
  return -1;
}

static void add_param(scFitParam *out, int *n, const char *name,
                      const char *unit) {
  scFitParam *p = &out[(*n)++];
  memset(p, 0, sizeof *p);
  snprintf(p->name, sizeof p->name, "%s", name);
  p->unit = unit;
  p->value = NAN;
  p->lo = -INFINITY;
  p->hi = INFINITY;
  p->ci_lo = p->ci_hi = NAN;
}

int sc_fit_parameters(const scFitProblem *pb, scFitParam *out) {
  int n = 0;
  if (pb->backbone != SC_FIT_TABLE) add_param(out, &n, "k", "N/m");
  add_param(out, &n, "loss", "-");
  add_param(out, &n, "omega1", "1/s");
  if (pb->omega2_free) add_param(out, &n, "omega2", "1/s");
  if (pb->backbone == SC_FIT_STOP || pb->backbone == SC_FIT_STOPS) {
    add_param(out, &n, "stop-gap", "m");
    add_param(out, &n, "stop-coef", "N/m^p");
    add_param(out, &n, "stop-exp", "-");
  }
  if (pb->backbone == SC_FIT_STOPS) {
    add_param(out, &n, "rebound-gap", "m");
    add_param(out, &n, "rebound-coef", "N/m^p");
    add_param(out, &n, "rebound-exp", "-");
  }
  if (pb->backbone == SC_FIT_TABLE) {
    size_t nodes = pb->ntable;
    if (nodes > SC_FIT_TABLE_MAX) nodes = SC_FIT_TABLE_MAX;
    for (size_t i = 0; i < nodes; ++i) {
      char name[16];
      snprintf(name, sizeof name, "f%d", (int)i + 1);
      add_param(out, &n, name, "N");
    }
  }
  return n;
}

static double param(const scFitParam *p, int n, const char *name) {
  int i = sc_fit_param_index(p, n, name);
  return i < 0 ? NAN : p[i].value;
}

// The table's abscissae: the given ones, or evenly over [lo, hi].
void fit_table_nodes(const scFitProblem *pb, double lo, double hi,
                        double *x) {
  bool given = false;
  for (size_t i = 0; i < pb->ntable; ++i) given = given || pb->table_x[i] != 0;
  for (size_t i = 0; i < pb->ntable; ++i)
    x[i] = given ? pb->table_x[i]
                 : lo + (hi - lo) * (double)i / (double)(pb->ntable - 1);
}

// The data's deflection range [m].
void fit_data_range(const scFitProblem *pb, double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    *lo = fmin(*lo, q->preload - q->amplitude);
    *hi = fmax(*hi, q->preload + q->amplitude);
  }
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    for (size_t i = 0; i < d->n; ++i) {
      *lo = fmin(*lo, d->x[i]);
      *hi = fmax(*hi, d->x[i]);
    }
  }
}

bool sc_fit_element(const scFitProblem *pb, const scFitParam *p, int n,
                    scSidParams *out, scError *err) {
  *out = sc_sid_default(0.0, param(p, n, "loss"), param(p, n, "omega1"));
  out->omega2 = pb->omega2_free ? param(p, n, "omega2") : out->omega1;
  out->scheme = pb->scheme;
  out->stiffness = pb->stiffness;
  if (pb->backbone == SC_FIT_TABLE) {
    double lo, hi, x[SC_FIT_TABLE_MAX], f[SC_FIT_TABLE_MAX];
    fit_data_range(pb, &lo, &hi);
    fit_table_nodes(pb, lo, hi, x);
    for (size_t i = 0; i < pb->ntable; ++i) {
      char name[16];
      snprintf(name, sizeof name, "f%d", (int)i + 1);
      f[i] = param(p, n, name);
    }
    if (!sc_curve_table(&out->curve, x, f, pb->ntable, err)) return false;
  } else {
    out->curve = sc_curve_linear(param(p, n, "k"));
    static const char *const side[2] = {"stop", "rebound"};
    for (int s = 0; s < 2; ++s) {
      if (s == 0 && pb->backbone == SC_FIT_LINEAR) continue;
      if (s == 1 && pb->backbone != SC_FIT_STOPS) continue;
      scStop *st = s == 0 ? &out->curve.compression : &out->curve.rebound;
      char g[24], c[24], e[24];
      snprintf(g, sizeof g, "%s-gap", side[s]);
      snprintf(c, sizeof c, "%s-coef", side[s]);
      snprintf(e, sizeof e, "%s-exp", side[s]);
      st->enabled = true;
      st->gap = param(p, n, g);
      st->coef = param(p, n, c);
      st->exponent = param(p, n, e);
    }
  }
  return sc_sid_validate(out, err);
}

Kind fit_kind_of(const char *name) {
  if (strcmp(name, "stop-gap") == 0 || strcmp(name, "rebound-gap") == 0 ||
      name[0] == 'f')
    return KIND_SIGNED;
  if (strstr(name, "-exp")) return KIND_ABOVE_1;
  return KIND_POSITIVE;
}

// The kind's map of a value to t and back.
static double plain_t(const Slot *s, double v) {
  return s->kind == KIND_POSITIVE ? log(v)
         : s->kind == KIND_ABOVE_1 ? log(v - 1.0)
                                   : v / s->scale;
}

static double plain_v(const Slot *s, double t) {
  return s->kind == KIND_POSITIVE ? exp(t)
         : s->kind == KIND_ABOVE_1 ? 1.0 + exp(t)
                                   : t * s->scale;
}

// p -> u: the kind's map, then for bounds a sine map (MINUIT's),
// u = asin(2 (t - tlo) / (thi - tlo) - 1), which keeps t inside for any u.
double fit_to_u(const Slot *s, const scFitParam *p, double v) {
  double t = plain_t(s, v);
  if (p->lo == -INFINITY) return t;
  double tlo = plain_t(s, p->lo), thi = plain_t(s, p->hi);
  return asin(fmax(-1.0, fmin(1.0, 2.0 * (t - tlo) / (thi - tlo) - 1.0)));
}

double fit_from_u(const Slot *s, const scFitParam *p, double u) {
  if (p->lo == -INFINITY) return plain_v(s, u);
  double tlo = plain_t(s, p->lo), thi = plain_t(s, p->hi);
  return plain_v(s, tlo + (thi - tlo) * 0.5 * (1.0 + sin(u)));
}
