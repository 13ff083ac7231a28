// Backbone curves: linear with progressive stops, and monotone cubic tables.
#include "sidcar/curve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

scCurve sc_curve_linear(double k) {
  scCurve c;
  memset(&c, 0, sizeof c);
  c.kind = SC_CURVE_LINEAR;
  c.k = k;
  return c;
}

// Fritsch & Carlson (1980), "Monotone piecewise cubic interpolation":
// three-point slopes, zero at local extrema, then limited to the circle
// alpha^2 + beta^2 <= 9 so that each interval stays monotone.
static void fritsch_carlson_slopes(const double *x, const double *f,
                                   size_t n, double *m) {
  for (size_t i = 0; i + 1 < n; ++i) {
    double d = (f[i + 1] - f[i]) / (x[i + 1] - x[i]);
    if (i == 0) m[0] = d;
    if (i + 1 == n - 1) {
      m[n - 1] = d;
    } else {
      double dn = (f[i + 2] - f[i + 1]) / (x[i + 2] - x[i + 1]);
      m[i + 1] = (d * dn > 0.0) ? 0.5 * (d + dn) : 0.0;
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    double d = (f[i + 1] - f[i]) / (x[i + 1] - x[i]);
    if (d == 0.0) {
      m[i] = 0.0;
      m[i + 1] = 0.0;
      continue;
    }
    double a = m[i] / d, b = m[i + 1] / d;
    double s = a * a + b * b;
    if (s > 9.0) {
      double tau = 3.0 / sqrt(s);
      m[i] = tau * a * d;
      m[i + 1] = tau * b * d;
    }
  }
}

static double table_eval(const scCurve *c, double x, double *tangent);

bool sc_curve_table(scCurve *curve, const double *x, const double *f,
                    size_t count, scError *err) {
  *curve = sc_curve_linear(0.0);
  if (count < 2) {
    sc_error_set(err, "curve table needs at least 2 points, got %zu", count);
    return false;
  }
  for (size_t i = 0; i < count; ++i) {
    if (!isfinite(x[i]) || !isfinite(f[i])) {
      sc_error_set(err, "curve table point %zu: x and f must be finite", i + 1);
      return false;
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      sc_error_set(err,
                   "curve table point %zu: x = %.17g is not greater than the "
                   "previous x = %.17g (abscissae must strictly increase)",
                   i + 1, x[i], x[i - 1]);
      return false;
    }
  }
  double *buf = malloc(3 * count * sizeof *buf);
  if (!buf) {
    sc_error_set(err, "curve table: out of memory for %zu points", count);
    return false;
  }
  curve->kind = SC_CURVE_TABLE;
  curve->count = count;
  curve->x = buf;
  curve->f = buf + count;
  curve->slope = buf + 2 * count;
  memcpy(curve->x, x, count * sizeof *x);
  memcpy(curve->f, f, count * sizeof *f);
  fritsch_carlson_slopes(curve->x, curve->f, count, curve->slope);
  double unused;
  curve->table_f0 = table_eval(curve, 0.0, &unused);
  return true;
}

void sc_curve_release(scCurve *curve) {
  if (curve->kind == SC_CURVE_TABLE) free(curve->x);
  *curve = sc_curve_linear(0.0);
}

static bool validate_stop(const scStop *s, const char *side, scError *err) {
  if (!s->enabled) return true;
  if (!isfinite(s->gap)) {
    sc_error_set(err, "%s stop gap must be finite (got %g)", side, s->gap);
    return false;
  }
  if (!isfinite(s->coef) || s->coef < 0.0) {
    sc_error_set(err, "%s stop coefficient must be finite and >= 0 (got %g)",
                 side, s->coef);
    return false;
  }
  if (!isfinite(s->exponent) || s->exponent < 1.0) {
    sc_error_set(err, "%s stop exponent must be finite and >= 1 (got %g)",
                 side, s->exponent);
    return false;
  }
  return true;
}

bool sc_curve_validate(const scCurve *c, scError *err) {
  switch (c->kind) {
  case SC_CURVE_LINEAR:
    if (!isfinite(c->k) || c->k < 0.0) {
      sc_error_set(err, "stiffness k must be finite and >= 0 (got %g)", c->k);
      return false;
    }
    return validate_stop(&c->compression, "compression", err) &&
           validate_stop(&c->rebound, "rebound", err);
  case SC_CURVE_TABLE:
    if (c->count < 2 || !c->x || !c->f || !c->slope) {
      sc_error_set(err, "curve table needs at least 2 points");
      return false;
    }
    for (size_t i = 1; i < c->count; ++i) {
      if (!(c->x[i] > c->x[i - 1])) {
        sc_error_set(err, "curve table point %zu: abscissae must strictly "
                          "increase", i + 1);
        return false;
      }
    }
    return true;
  }
  sc_error_set(err, "unknown curve kind %d", (int)c->kind);
  return false;
}

// d^p for d > 0, with the common integer exponents done without pow().
static double stop_power(double d, double p, double *dpow_prime) {
  if (p == 2.0) {
    *dpow_prime = 2.0 * d;
    return d * d;
  }
  if (p == 1.0) {
    *dpow_prime = 1.0;
    return d;
  }
  if (p == 3.0) {
    *dpow_prime = 3.0 * d * d;
    return d * d * d;
  }
  double dp1 = pow(d, p - 1.0);
  *dpow_prime = p * dp1;
  return dp1 * d;
}

static double table_eval_at(const scCurve *c, double x, double *tangent,
                            size_t *hint) {
  const double *xs = c->x, *fs = c->f, *ms = c->slope;
  size_t n = c->count;
  if (x <= xs[0]) {
    *tangent = ms[0];
    return fs[0] + ms[0] * (x - xs[0]);
  }
  if (x >= xs[n - 1]) {
    *tangent = ms[n - 1];
    return fs[n - 1] + ms[n - 1] * (x - xs[n - 1]);
  }
  size_t lo;
  size_t h = *hint;
  // Deflections move little from step to step: try the last interval and
  // its neighbours before a binary search.
  if (h + 1 < n && xs[h] <= x && x < xs[h + 1]) {
    lo = h;
  } else if (h + 2 < n && xs[h + 1] <= x && x < xs[h + 2]) {
    lo = h + 1;
  } else if (h >= 1 && h < n && xs[h - 1] <= x && x < xs[h]) {
    lo = h - 1;
  } else {
    size_t hi = n - 1; // xs[lo] <= x < xs[hi]
    lo = 0;
    while (hi - lo > 1) {
      size_t mid = lo + (hi - lo) / 2;
      if (xs[mid] <= x) lo = mid;
      else hi = mid;
    }
  }
  *hint = lo;
  size_t hi = lo + 1;
  double width = xs[hi] - xs[lo];
  double inv = 1.0 / width;
  double t = (x - xs[lo]) * inv;
  double t2 = t * t, t3 = t2 * t;
  double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t;
  double h01 = -2.0 * t3 + 3.0 * t2, h11 = t3 - t2;
  *tangent = (6.0 * t2 - 6.0 * t) * (fs[lo] - fs[hi]) * inv +
             (3.0 * t2 - 4.0 * t + 1.0) * ms[lo] +
             (3.0 * t2 - 2.0 * t) * ms[hi];
  return h00 * fs[lo] + h10 * width * ms[lo] + h01 * fs[hi] +
         h11 * width * ms[hi];
}

static double table_eval(const scCurve *c, double x, double *tangent) {
  size_t hint = 0;
  return table_eval_at(c, x, tangent, &hint);
}

double sc_curve_eval_hint(const scCurve *c, double x, double *tangent,
                          size_t *hint) {
  if (c->kind == SC_CURVE_TABLE) return table_eval_at(c, x, tangent, hint);
  return sc_curve_eval(c, x, tangent);
}

double sc_curve_eval(const scCurve *c, double x, double *tangent) {
  if (c->kind == SC_CURVE_TABLE) return table_eval(c, x, tangent);
  double f = x * c->k;
  double df = c->k;
  if (c->compression.enabled && x > c->compression.gap) {
    double dp;
    f += c->compression.coef *
         stop_power(x - c->compression.gap, c->compression.exponent, &dp);
    df += c->compression.coef * dp;
  }
  if (c->rebound.enabled && -x > c->rebound.gap) {
    double dp;
    f -= c->rebound.coef *
         stop_power(-x - c->rebound.gap, c->rebound.exponent, &dp);
    df += c->rebound.coef * dp;
  }
  *tangent = df;
  return f;
}

double sc_curve_force_at_zero(const scCurve *c) {
  if (c->kind == SC_CURVE_TABLE) return c->table_f0;
  bool comp = c->compression.enabled && c->compression.gap < 0.0;
  bool reb = c->rebound.enabled && c->rebound.gap < 0.0;
  return (comp || reb) ? sc_curve_force(c, 0.0) : 0.0;
}

double sc_curve_force(const scCurve *c, double x) {
  double unused;
  return sc_curve_eval(c, x, &unused);
}
