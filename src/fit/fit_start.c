// Start values from the data (docs/fit.md, "Method").
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"

static int compare_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, size_t n) {
  qsort(v, n, sizeof *v, compare_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct Start {
  double k, loss, omega, xmax, xmin, fmax, fmin; // [N/m], -, 1/s, m, N
} Start;

// From sine tests: k from the least deflected test, tg the median, omega
// 1 % of the lowest frequency (the paper's advice).
static void start_from_points(const scFitProblem *pb, Start *s) {
  size_t best = 0;
  double *tg = malloc(pb->npoints * sizeof *tg);
  double fmin_hz = INFINITY;
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    const scFitPoint *b = &pb->points[best];
    if (fabs(q->preload) + q->amplitude < fabs(b->preload) + b->amplitude)
      best = i;
    if (tg) tg[i] = tan(q->loss_deg * M_PI / 180.0);
    fmin_hz = fmin(fmin_hz, q->freq_hz);
  }
  const scFitPoint *b = &pb->points[best];
  s->k = b->stiffness * cos(b->loss_deg * M_PI / 180.0);
  s->loss = tg ? median(tg, pb->npoints) : 0.2;
  s->omega = 0.01 * 2.0 * M_PI * fmin_hz;
  free(tg);
  // The stops: the force the linear part would not give at the extremes.
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    double k = q->stiffness * cos(q->loss_deg * M_PI / 180.0);
    double top = q->preload + q->amplitude, bottom = q->preload - q->amplitude;
    if (top >= s->xmax) {
      s->xmax = top;
      s->fmax = fmax(s->fmax, (k - s->k) * q->amplitude);
    }
    if (bottom <= s->xmin) {
      s->xmin = bottom;
      s->fmin = fmax(s->fmin, (k - s->k) * q->amplitude);
    }
  }
}

// From histories: k by least squares of f on x over the middle half of
// the deflections, tg from the work: one tone dissipates pi k tg X^2 a
// cycle while the integral of k |x| |dx| is 2 k X^2.
static void start_from_histories(const scFitProblem *pb, Start *s) {
  double sx = 0, sf = 0, sxx = 0, sxf = 0, cnt = 0, work = 0, norm = 0;
  double span = fmax(s->xmax, -s->xmin);
  size_t crossings = 0;
  double duration = 0;
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    double mean = 0;
    for (size_t i = 0; i < d->n; ++i) mean += d->x[i] / (double)d->n;
    for (size_t i = 0; i < d->n; ++i) {
      if (fabs(d->x[i]) <= 0.5 * span) {
        sx += d->x[i], sf += d->f[i], cnt += 1;
        sxx += d->x[i] * d->x[i], sxf += d->x[i] * d->f[i];
      }
      if (i + 1 < d->n) {
        if (d->x[i] < mean && d->x[i + 1] >= mean) ++crossings;
        double dx = d->x[i + 1] - d->x[i];
        work += 0.5 * (d->f[i] + d->f[i + 1]) * dx;
        norm += fabs(0.5 * (d->x[i] + d->x[i + 1])) * fabs(dx);
      }
    }
    duration += d->t[d->n - 1] - d->t[0];
  }
  double det = cnt * sxx - sx * sx;
  s->k = det > 0 ? (cnt * sxf - sx * sf) / det : 0;
  if (!(s->k > 0)) s->k = 1.0;
  s->loss = norm > 0 ? 2.0 * work / (M_PI * s->k * norm) : 0.2;
  if (!(s->loss > 0.01)) s->loss = 0.01;
  if (s->loss > 2) s->loss = 2;
  double f_hz = duration > 0 && crossings > 0 ? crossings / duration : 1.0;
  s->omega = 0.01 * 2.0 * M_PI * f_hz;
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    for (size_t i = 0; i < d->n; ++i) {
      double extra = d->f[i] - s->k * d->x[i];
      if (d->x[i] > 0.75 * s->xmax) s->fmax = fmax(s->fmax, extra);
      if (d->x[i] < 0.75 * s->xmin) s->fmin = fmax(s->fmin, -extra);
    }
  }
}

static void set_start(scFitParam *p, int n, const char *name, double v) {
  int i = sc_fit_param_index(p, n, name);
  if (i < 0 || !isnan(p[i].value)) return;
  if (p[i].lo > -INFINITY && !(v > p[i].lo && v < p[i].hi))
    v = 0.5 * (p[i].lo + p[i].hi);
  p[i].value = v;
}

void fit_fill_starts(const scFitProblem *pb, scFitParam *p, int n) {
  Start s;
  memset(&s, 0, sizeof s);
  fit_data_range(pb, &s.xmin, &s.xmax);
  if (pb->npoints)
    start_from_points(pb, &s);
  else
    start_from_histories(pb, &s);
  if (!(s.k > 0) || !isfinite(s.k)) s.k = 1.0;
  set_start(p, n, "k", s.k);
  set_start(p, n, "loss", s.loss);
  set_start(p, n, "omega1", s.omega);
  set_start(p, n, "omega2", s.omega);
  // SID is rate-independent only for omega << the motion's: above 0.3 of
  // the lowest test frequency (2 pi f_min) its loss factor there is no
  // longer tg(phi) but rises with frequency, and the law could pass for a
  // viscous damper. Unless bounds are given, the rates stay below that.
  double top = 30.0 * s.omega; // 0.3 (2 pi f_min) [1/s]
  for (int k = 0; k < 2; ++k) {
    int i = sc_fit_param_index(p, n, k == 0 ? "omega1" : "omega2");
    if (i < 0 || p[i].fixed || p[i].lo > -INFINITY) continue;
    p[i].lo = 1e-9 * top;
    p[i].hi = top;
    p[i].value = fmin(p[i].value, 0.5 * top);
  }
  // A stop at half the largest deflection, stiff enough to carry the
  // extra force at the extreme with the exponent 2.
  double up = fmax(s.xmax, 1e-12), down = fmax(-s.xmin, 1e-12);
  set_start(p, n, "stop-gap", 0.5 * up);
  set_start(p, n, "stop-coef",
            fmax(s.fmax, 0.05 * s.k * up) / (0.25 * up * up));
  set_start(p, n, "stop-exp", 2.0);
  set_start(p, n, "rebound-gap", 0.5 * down);
  set_start(p, n, "rebound-coef",
            fmax(s.fmin, 0.05 * s.k * down) / (0.25 * down * down));
  set_start(p, n, "rebound-exp", 2.0);
  if (pb->backbone == SC_FIT_TABLE) {
    double x[SC_FIT_TABLE_MAX];
    fit_table_nodes(pb, s.xmin, s.xmax, x);
    for (size_t i = 0; i < pb->ntable; ++i) {
      char name[16];
      snprintf(name, sizeof name, "f%d", (int)i + 1);
      set_start(p, n, name, s.k * x[i]);
    }
  }
}
