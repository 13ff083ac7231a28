// SID parameters from measured data by least squares through the rig's own
// simulation (fit.h, docs/fit.md). The free parameters are mapped to an
// unconstrained vector u (log for positive ones, so the fit works in
// relative terms whatever the units), MINPACK's lmder minimises the sum
// of squared relative residuals over u, and covar gives the covariance
// of u at the solution.
#include "sidcar/fit.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cminpack.h>

#include "sidcar/rig.h"

const char *const sc_fit_backbone_names[] = {"linear", "stop", "stops",
                                             "table", NULL};

// How a parameter maps to the unconstrained u.
typedef enum Kind {
  KIND_POSITIVE, // u = ln p
  KIND_SIGNED,   // u = p / scale
  KIND_ABOVE_1,  // u = ln(p - 1): a stop's exponent, >= 1
} Kind;

typedef struct Slot {
  Kind kind;
  double scale; // KIND_SIGNED: the value's typical size
} Slot;

// MINPACK's ftol and xtol: stop when an iteration lowers the sum of
// squares by less than this share, or moves u by less than this. A
// 1e-8 change of the sum of squares moves the parameters by about 1e-4 of
// their standard errors: far below what the data say.
static const double kTolerance = 1e-8;
// Finite-difference steps of the Jacobian in u (lm_function), a relative
// step of a positive parameter. The fit's forward 1e-6 finds the minimum
// to round-off (noise-free data: the appendix's loops to an RMS of
// 8e-8). The intervals need the data's curvature, not a sample's: the
// damping term sqrt(|y v|) has an infinite slope where y crosses zero at
// a sample, and a small step measures that one sample's slope, which
// J^T J squares. With forward steps of 1e-8, 1e-6 and 1e-4 the interval of
// omega_1 came out 9, 2 and (for force histories) 20 times too narrow
// against the profile of the sum of squares; central steps of 1e-2 (1 %
// of a positive parameter) agree with the profile.
static const double kFitStep = 1e-6, kIntervalStep = 1e-2;
// Two-sided 95 % of a normal distribution.
static const double kZ95 = 1.959963984540054;

// Two-sided 95 % of Student's t with dof degrees of freedom (sigma is
// estimated from the residuals): the Cornish-Fisher series in 1/dof,
// within 0.1 % of the table from 5 degrees of freedom on.
static double t95(int dof) {
  double z = kZ95, v = dof > 1 ? dof : 1;
  return z + (z * z * z + z) / (4 * v) +
         (5 * pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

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
      snprintf(name, sizeof name, "f%zu", i + 1);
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
static void table_nodes(const scFitProblem *pb, double lo, double hi,
                        double *x) {
  bool given = false;
  for (size_t i = 0; i < pb->ntable; ++i) given = given || pb->table_x[i] != 0;
  for (size_t i = 0; i < pb->ntable; ++i)
    x[i] = given ? pb->table_x[i]
                 : lo + (hi - lo) * (double)i / (double)(pb->ntable - 1);
}

// The data's deflection range [m].
static void data_range(const scFitProblem *pb, double *lo, double *hi) {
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
    data_range(pb, &lo, &hi);
    table_nodes(pb, lo, hi, x);
    for (size_t i = 0; i < pb->ntable; ++i) {
      char name[16];
      snprintf(name, sizeof name, "f%zu", i + 1);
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

// ---------------------------------------------------------------------------
// Start values from the data.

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

static void fill_starts(const scFitProblem *pb, scFitParam *p, int n) {
  Start s;
  memset(&s, 0, sizeof s);
  data_range(pb, &s.xmin, &s.xmax);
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
    table_nodes(pb, s.xmin, s.xmax, x);
    for (size_t i = 0; i < pb->ntable; ++i) {
      char name[16];
      snprintf(name, sizeof name, "f%zu", i + 1);
      set_start(p, n, name, s.k * x[i]);
    }
  }
}

// ---------------------------------------------------------------------------
// The residuals.

typedef struct Fit {
  const scFitProblem *pb;
  scFitParam *p; // working copy: values are set from u
  int np;
  int free_index[SC_FIT_MAX_PARAMS]; // u[j] is p[free_index[j]]
  Slot slot[SC_FIT_MAX_PARAMS];
  int nfree;
  double *history_scale; // RMS of each history's force [N]
  double *work_f;        // a history's simulated forces
  double *work_v;
  size_t work_n;
  double *work_res; // 2 m: the Jacobian's base and stepped residuals
  double *work_u;   // n: the stepped parameters
  scError err;
  bool failed;
  bool nonfinite; // the last residuals were not finite
  int budget;     // evaluations allowed (the Jacobian's differences count)
  double jacobian_step; // finite-difference step in u
  bool central;          // central differences (the intervals)
  bool out_of_budget;
  int evaluations;
} Fit;

static Kind kind_of(const char *name) {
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
static double to_u(const Slot *s, const scFitParam *p, double v) {
  double t = plain_t(s, v);
  if (p->lo == -INFINITY) return t;
  double tlo = plain_t(s, p->lo), thi = plain_t(s, p->hi);
  return asin(fmax(-1.0, fmin(1.0, 2.0 * (t - tlo) / (thi - tlo) - 1.0)));
}

static double from_u(const Slot *s, const scFitParam *p, double u) {
  if (p->lo == -INFINITY) return plain_v(s, u);
  double tlo = plain_t(s, p->lo), thi = plain_t(s, p->hi);
  return plain_v(s, tlo + (thi - tlo) * 0.5 * (1.0 + sin(u)));
}

static size_t count_residuals(const scFitProblem *pb) {
  size_t m = 2 * pb->npoints;
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    for (size_t i = 0; i + 1 < d->n; ++i) m += d->t[i] >= d->t_from;
  }
  return m;
}

// The residuals of the element `e`: points first, then history samples.
// Fills the fitted values in r when not NULL.
static bool residuals(Fit *F, const scSidParams *e, double *res,
                      scFitResult *r) {
  const scFitProblem *pb = F->pb;
  int spc = pb->samples_per_cycle > 0 ? pb->samples_per_cycle : 512;
  size_t m = 0;
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    scRigSummary s;
    if (!sc_rig_steady(e, q->freq_hz, q->amplitude, q->preload, spc, 4, &s,
                       &F->err))
      return false;
    double tg = tan(s.loss_angle_deg * M_PI / 180.0);
    double tg_meas = tan(q->loss_deg * M_PI / 180.0);
    res[m++] = log(s.dynamic_stiffness / q->stiffness);
    res[m++] = log(tg / tg_meas);
    if (r) {
      r->point_stiffness[i] = s.dynamic_stiffness;
      r->point_loss_deg[i] = s.loss_angle_deg;
      r->point_res_k[i] = res[m - 2];
      r->point_res_tg[i] = res[m - 1];
    }
  }
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    if (!sc_rig_drive(e, d->t, d->x, d->n, F->work_v, F->work_f, NULL,
                      &F->err))
      return false;
    double sum = 0, cnt = 0;
    for (size_t i = 0; i + 1 < d->n; ++i) {
      if (d->t[i] < d->t_from) continue;
      double rel = (F->work_f[i] - d->f[i]) / F->history_scale[h];
      res[m++] = rel;
      sum += rel * rel;
      cnt += 1;
    }
    if (r) {
      memcpy(r->history_f[h], F->work_f, (d->n - 1) * sizeof(double));
      r->history_rms[h] = cnt > 0 ? sqrt(sum / cnt) : 0;
    }
  }
  for (size_t i = 0; i < m; ++i) {
    if (!isfinite(res[i])) {
      sc_error_set(&F->err, "the simulation gave a result that is not "
                            "finite (residual %zu)", i + 1);
      F->nonfinite = true;
      return false;
    }
  }
  return true;
}

static void apply_u(Fit *F, const double *u) {
  for (int j = 0; j < F->nfree; ++j) {
    int i = F->free_index[j];
    F->p[i].value = from_u(&F->slot[i], &F->p[i], u[j]);
  }
}

// The residuals at u; false stops the fit (F->failed).
static bool evaluate(Fit *F, int m, const double *u, double *res) {
  if (F->evaluations >= F->budget) {
    F->out_of_budget = true;
    return false;
  }
  ++F->evaluations;
  apply_u(F, u);
  scSidParams e;
  if (!sc_fit_element(F->pb, F->p, F->np, &e, &F->err)) {
    // A table whose forces went non-monotone where the law needs them is
    // a bad step, not a bad problem: push MINPACK back.
    for (int i = 0; i < m; ++i) res[i] = 1e3;
    return true;
  }
  F->nonfinite = false;
  bool ok = residuals(F, &e, res, NULL);
  sc_curve_release(&e.curve);
  if (!ok && F->nonfinite) {
    // A step into parameters where the law's integrator blows up (the
    // paper's Euler for omega dt > 2): also a bad step.
    for (int i = 0; i < m; ++i) res[i] = 1e3;
    return true;
  }
  F->failed = !ok;
  return ok;
}

// MINPACK's callback (lmder): the residuals (iflag 1) or their Jacobian
// (iflag 2) at u, by forward differences with a step of kJacobianStep
// max(1, |u|), never zero (MINPACK's own differences step by a share of
// |u|: nothing at u = 0). A negative return stops the fit.
static int lm_function(void *ctx, int m, int n, const double *u, double *res,
                       double *fjac, int ldfjac, int iflag) {
  Fit *F = ctx;
  if (iflag == 0) return 0; // nprint = 0: never asked
  if (iflag == 1) return evaluate(F, m, u, res) ? 0 : -1;
  // Forward differences from u (the fit), or central ones about it (the
  // intervals: base is then the step back).
  double *base = F->work_res, *step = F->work_res + m;
  double *uu = F->work_u;
  if (!F->central && !evaluate(F, m, u, base)) return -1;
  for (int j = 0; j < n; ++j) {
    double h = F->jacobian_step * fmax(1.0, fabs(u[j]));
    memcpy(uu, u, (size_t)n * sizeof *uu);
    uu[j] = u[j] + h;
    double span = uu[j] - u[j]; // the step as represented
    if (!evaluate(F, m, uu, step)) return -1;
    if (F->central) {
      uu[j] = u[j] - h;
      span = (u[j] + h) - uu[j];
      if (!evaluate(F, m, uu, base)) return -1;
    }
    for (int i = 0; i < m; ++i)
      fjac[(size_t)j * (size_t)ldfjac + (size_t)i] = (step[i] - base[i]) / span;
  }
  return 0;
}

// ---------------------------------------------------------------------------

static bool check_problem(const scFitProblem *pb, const scFitParam *p, int n,
                          scError *err) {
  if (pb->npoints == 0 && pb->nhistories == 0) {
    sc_error_set(err, "no data: give sine tests or histories");
    return false;
  }
  if (pb->scheme != SC_SID_EXACT && pb->scheme != SC_SID_PAPER &&
      pb->scheme != SC_SID_REVERSAL) {
    sc_error_set(err, "scheme '%s' cannot be fitted (exact, paper or "
                      "reversal: the SID laws)", sc_sid_scheme_name(pb->scheme));
    return false;
  }
  if (pb->stiffness == SC_SID_FIXED) {
    sc_error_set(err, "stiffness 'fixed' cannot be fitted (secant or "
                      "tangent)");
    return false;
  }
  if (pb->backbone == SC_FIT_TABLE &&
      (pb->ntable < 2 || pb->ntable > SC_FIT_TABLE_MAX)) {
    sc_error_set(err, "a table needs 2 to %d nodes (got %zu)",
                 SC_FIT_TABLE_MAX, pb->ntable);
    return false;
  }
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    const char *why = !(q->freq_hz > 0)      ? "the frequency must be > 0"
                      : !(q->amplitude > 0)  ? "the amplitude must be > 0"
                      : !isfinite(q->preload) ? "the preload must be finite"
                      : !(q->stiffness > 0)  ? "the stiffness must be > 0"
                      : !(q->loss_deg > 0 && q->loss_deg < 90)
                          ? "the loss angle must be in (0, 90) degrees"
                          : NULL;
    if (why) {
      sc_error_set(err, "line %zu: %s", q->line, why);
      return false;
    }
  }
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    if (d->n < 3) {
      sc_error_set(err, "%s: needs at least 3 samples", d->name);
      return false;
    }
    size_t used = 0;
    for (size_t i = 0; i + 1 < d->n; ++i) used += d->t[i] >= d->t_from;
    if (used == 0) {
      sc_error_set(err, "%s: no sample at or after t = %g s", d->name,
                   d->t_from);
      return false;
    }
  }
  int nfree = 0;
  for (int i = 0; i < n; ++i) {
    const scFitParam *q = &p[i];
    bool bounded = q->lo > -INFINITY || q->hi < INFINITY;
    if (bounded && !(isfinite(q->lo) && isfinite(q->hi) && q->lo < q->hi)) {
      sc_error_set(err, "parameter '%s': bounds need lo < hi, both finite "
                        "(got %g:%g)", q->name, q->lo, q->hi);
      return false;
    }
    Kind k = kind_of(q->name);
    double least = k == KIND_POSITIVE ? 0.0 : k == KIND_ABOVE_1 ? 1.0 : -INFINITY;
    if (bounded && !(q->lo > least)) {
      sc_error_set(err, "parameter '%s': the lower bound must be > %g (got "
                        "%g)", q->name, least, q->lo);
      return false;
    }
    if (!isnan(q->value) && (!isfinite(q->value) || !(q->value > least) ||
                             (bounded && !(q->value >= q->lo &&
                                           q->value <= q->hi)))) {
      sc_error_set(err, "parameter '%s': start %g is outside its range "
                        "(> %g%s)", q->name, q->value, least,
                   bounded ? " and within its bounds" : "");
      return false;
    }
    if (q->fixed && isnan(q->value)) {
      sc_error_set(err, "parameter '%s' is fixed but has no value", q->name);
      return false;
    }
    nfree += !q->fixed;
  }
  if (nfree == 0) {
    sc_error_set(err, "every parameter is fixed: nothing to fit");
    return false;
  }
  size_t m = count_residuals(pb);
  if (m < (size_t)nfree) {
    sc_error_set(err, "%zu data for %d free parameters: need at least as "
                      "many data as parameters", m, nfree);
    return false;
  }
  return true;
}

// d ln tg / d ln f of the measured sine tests, least squares.
static double measured_loss_slope(const scFitProblem *pb) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (size_t i = 0; i < pb->npoints; ++i) {
    double x = log(pb->points[i].freq_hz);
    double y = log(tan(pb->points[i].loss_deg * M_PI / 180.0));
    sx += x, sy += y, sxx += x * x, sxy += x * y, n += 1;
  }
  double det = n * sxx - sx * sx;
  return det > 1e-9 * n * n ? (n * sxy - sx * sy) / det : 0.0;
}

// (J^T J)^-1 of the m x n Jacobian J (column-major) into cov (n x n), by
// Gauss-Jordan on the normal matrix with the pivots in order. A pivot
// below 1e-12 of its diagonal's start means the column depends on the
// others: that parameter has no variance of its own (cov 0, dep true).
static void normal_inverse(const double *J, int m, int n, double *cov,
                           bool *dep) {
  double *a = malloc((size_t)n * (size_t)n * sizeof *a);
  if (!a) {
    for (int j = 0; j < n; ++j) dep[j] = true;
    return;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double sum = 0;
      for (int k = 0; k < m; ++k)
        sum += J[(size_t)i * m + k] * J[(size_t)j * m + k];
      a[i * n + j] = sum;
      cov[i * n + j] = i == j;
    }
  double *start = malloc((size_t)n * sizeof *start);
  for (int c = 0; c < n; ++c) start[c] = start ? a[c * n + c] : 0;
  for (int c = 0; c < n; ++c) {
    // The reduced pivot: what of this column the earlier ones leave.
    dep[c] = !start || !(a[c * n + c] > 1e-12 * start[c]);
    if (dep[c]) {
      for (int j = 0; j < n; ++j) cov[c * n + j] = cov[j * n + c] = 0;
      continue;
    }
    double piv = a[c * n + c];
    for (int j = 0; j < n; ++j) {
      a[c * n + j] /= piv;
      cov[c * n + j] /= piv;
    }
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      double f = a[r * n + c];
      for (int j = 0; j < n; ++j) {
        a[r * n + j] -= f * a[c * n + j];
        cov[r * n + j] -= f * cov[c * n + j];
      }
    }
  }
  free(start);
  free(a);
}

// Confidence intervals from the covariance of u at the solution, sigma^2
// (J^T J)^-1 with sigma^2 = the residuals' sum of squares / (m - n) and J
// the Jacobian there (computed afresh: lmder's last one can be from an
// earlier iterate), u +- z sigma mapped back, so a positive parameter's
// interval is multiplicative.
static void confidence(Fit *F, int m, double fsumsq, const double *u,
                       scFitParam *out) {
  int n = F->nfree;
  double *J = malloc((size_t)m * (size_t)n * sizeof *J);
  double *cov = malloc((size_t)n * (size_t)n * sizeof *cov);
  double *diag0 = malloc((size_t)n * sizeof *diag0);
  bool *dep = malloc((size_t)n * sizeof *dep);
  bool ok = J && cov && diag0 && dep &&
            lm_function(F, m, n, u, F->work_res, J, m, 2) == 0;
  apply_u(F, u); // the differences moved the values
  if (ok) {
    for (int j = 0; j < n; ++j) {
      double sum = 0;
      for (int k = 0; k < m; ++k) sum += J[(size_t)j * m + k] * J[(size_t)j * m + k];
      diag0[j] = sum;
    }
    normal_inverse(J, m, n, cov, dep);
  }
  double sigma2 = m > n ? fsumsq / (m - n) : 0.0;
  for (int j = 0; ok && j < n; ++j) {
    int i = F->free_index[j];
    double unscaled = cov[j * n + j];
    scFitParam *q = &out[i];
    // A column with (nearly) no effect, or one the others explain: the
    // variance of its own coefficient dwarfs what its column alone gives.
    if (dep[j] || !(diag0[j] > 0) || !(unscaled > 0) || !isfinite(unscaled) ||
        unscaled * diag0[j] > 1e12) {
      q->identifiability = 2;
      q->ci_lo = -INFINITY;
      q->ci_hi = INFINITY;
      continue;
    }
    double var = sigma2 * unscaled;
    double sd = sqrt(var);
    double a = from_u(&F->slot[i], q, u[j] - t95(m - n) * sd);
    double b = from_u(&F->slot[i], q, u[j] + t95(m - n) * sd);
    q->ci_lo = fmin(a, b);
    q->ci_hi = fmax(a, b);
    // With bounds the sine map folds: the interval is at least the value.
    q->ci_lo = fmin(q->ci_lo, q->value);
    q->ci_hi = fmax(q->ci_hi, q->value);
    // Weak: the interval spans more than a factor 2 (of p - 1 for an
    // exponent), or more than the value's scale for a signed one.
    Kind k = F->slot[i].kind;
    double base = k == KIND_ABOVE_1 ? 1.0 : 0.0;
    bool weak = k == KIND_SIGNED
                    ? q->ci_hi - q->ci_lo >
                          fmax(fabs(q->value), F->slot[i].scale)
                    : q->ci_hi - base > 2.0 * (q->ci_lo - base);
    q->identifiability = weak ? 1 : 0;
  }
  free(J);
  free(cov);
  free(diag0);
  free(dep);
}

// The sum of squares with u's free parameter j held at uj and the others
// fitted again from u (lmder, as the fit); their fit in u_out.
static double refit(Fit *F, int m, int j, double uj, const double *u,
                    double *u_out) {
  Fit G = *F;
  G.central = false;
  G.jacobian_step = kFitStep;
  G.budget = 100 * (F->nfree + 2);
  G.evaluations = 0;
  G.out_of_budget = false;
  scFitParam held[SC_FIT_MAX_PARAMS];
  memcpy(held, F->p, (size_t)F->np * sizeof *held);
  G.p = held;
  int target = F->free_index[j];
  held[target].value = from_u(&F->slot[target], &held[target], uj);
  G.nfree = 0;
  for (int k = 0; k < F->nfree; ++k)
    if (k != j) G.free_index[G.nfree++] = F->free_index[k];
  int n = G.nfree;
  double ssr = INFINITY;
  double *v = malloc((size_t)(n + 1) * sizeof *v);
  double *res = malloc((size_t)m * sizeof *res);
  double *fjac = malloc((size_t)m * (size_t)(n + 1) * sizeof *fjac);
  double *wa = malloc((size_t)(6 * (n + 1) + m) * sizeof *wa);
  int *ipvt = malloc((size_t)(n + 1) * sizeof *ipvt);
  if (v && res && fjac && wa && ipvt) {
    for (int k = 0, c = 0; k < F->nfree; ++k)
      if (k != j) v[c++] = u[k];
    int info = 1, nfev = 0, njev = 0;
    if (n > 0)
      info = __cminpack_func__(lmder)(
          lm_function, &G, m, n, v, res, fjac, m, kTolerance, kTolerance, 0.0,
          G.budget, wa, 1, 100.0, 0, &nfev, &njev, ipvt, wa + n, wa + 2 * n,
          wa + 3 * n, wa + 4 * n, wa + 5 * n);
    else
      info = evaluate(&G, m, v, res) ? 1 : -1;
    if (info > 0 || G.out_of_budget) {
      evaluate(&G, m, v, res); // the residuals at the last accepted point
      ssr = 0;
      for (int i = 0; i < m; ++i) ssr += res[i] * res[i];
      for (int k = 0, c = 0; k < F->nfree; ++k)
        u_out[k] = k == j ? uj : v[c++];
    }
  }
  F->evaluations += G.evaluations;
  free(v);
  free(res);
  free(fjac);
  free(wa);
  free(ipvt);
  return ssr;
}

// One end of the profile interval of free parameter j: where the sum of
// squares, the others refitted, reaches `target`, walking from u in
// direction dir (+1, -1) with a first step `step` doubled until it is
// passed, then bisected. A bounded parameter's u stays in [-pi/2, pi/2]
// (the sine map's range): an end that is not reached there is the bound.
static double profile_end(Fit *F, int m, int j, const double *u, double step,
                          int dir, double target) {
  int i = F->free_index[j];
  bool bounded = F->p[i].lo > -INFINITY;
  double limit = bounded ? dir * M_PI / 2 : dir * 40.0 + u[j];
  double inner = u[j], outer = NAN;
  double *start = malloc((size_t)F->nfree * sizeof *start);
  double *trial = malloc((size_t)F->nfree * sizeof *trial);
  if (!start || !trial) {
    free(start);
    free(trial);
    return dir > 0 ? INFINITY : -INFINITY;
  }
  memcpy(start, u, (size_t)F->nfree * sizeof *start);
  for (int k = 0; k < 16; ++k) {
    double uj = u[j] + dir * step;
    if (dir * (uj - limit) >= 0) uj = limit;
    double ssr = refit(F, m, j, uj, start, trial);
    if (ssr >= target) {
      outer = uj;
      break;
    }
    inner = uj;
    memcpy(start, trial, (size_t)F->nfree * sizeof *start);
    if (uj == limit) break;
    step *= 2.0;
  }
  if (isnan(outer)) { // never reached: the data do not bound it this way
    free(start);
    free(trial);
    if (bounded) return limit;
    return dir > 0 ? INFINITY : -INFINITY;
  }
  for (int k = 0; k < 10; ++k) {
    double mid = 0.5 * (inner + outer);
    double ssr = refit(F, m, j, mid, start, trial);
    if (ssr >= target) {
      outer = mid;
    } else {
      inner = mid;
      memcpy(start, trial, (size_t)F->nfree * sizeof *start);
    }
  }
  free(start);
  free(trial);
  return 0.5 * (inner + outer);
}

// The rates' intervals from the profile of the sum of squares: the
// linearised ones above assume the residuals change linearly with the
// parameter, which the rates violate (they move y, and the damping's
// sqrt(|y|) has a cusp where y crosses zero). The interval is where the
// refitted sum of squares stays within z^2 sigma^2 of the minimum.
static void profile_rates(Fit *F, int m, double fsumsq, const double *u,
                          scFitParam *out) {
  int n = F->nfree;
  double sigma2 = m > n ? fsumsq / (m - n) : 0.0;
  double t = t95(m - n);
  double target = fsumsq + t * t * sigma2;
  if (!(sigma2 > 0)) return; // exact data: the linearised zero width
  for (int j = 0; j < n; ++j) {
    int i = F->free_index[j];
    if (strncmp(out[i].name, "omega", 5) != 0) continue;
    if (out[i].identifiability == 2) continue;
    // First step: the linearised half-width, at least 0.05 in u.
    double lin = fabs(to_u(&F->slot[i], &out[i], out[i].ci_hi) - u[j]);
    double step = fmax(isfinite(lin) ? 0.5 * lin : 0.05, 0.05);
    double a = profile_end(F, m, j, u, step, -1, target);
    double b = profile_end(F, m, j, u, step, +1, target);
    out[i].ci_lo = isfinite(a) ? from_u(&F->slot[i], &out[i], a) : 0.0;
    out[i].ci_hi = isfinite(b) ? from_u(&F->slot[i], &out[i], b) : INFINITY;
    out[i].ci_lo = fmin(out[i].ci_lo, out[i].value);
    out[i].ci_hi = fmax(out[i].ci_hi, out[i].value);
    out[i].identifiability =
        out[i].ci_hi > 2.0 * out[i].ci_lo ? 1 : 0;
  }
  apply_u(F, u);
}

bool sc_fit_run(const scFitProblem *pb, const scFitParam *params, int nparam,
                scFitResult *out, scError *err) {
  memset(out, 0, sizeof *out);
  if (!check_problem(pb, params, nparam, err)) return false;
  out->nparam = nparam;
  memcpy(out->param, params, (size_t)nparam * sizeof *params);
  scFitParam *p = out->param;
  fill_starts(pb, p, nparam);

  Fit F;
  memset(&F, 0, sizeof F);
  F.pb = pb;
  F.p = p;
  F.np = nparam;
  double lo, hi;
  data_range(pb, &lo, &hi);
  double x_scale = fmax(fmax(fabs(lo), fabs(hi)), 1e-12); // [m]
  for (int i = 0; i < nparam; ++i) {
    F.slot[i].kind = kind_of(p[i].name);
    F.slot[i].scale = p[i].name[0] == 'f'
                          ? fmax(fabs(p[i].value), 1e-3 * fabs(p[0].value) + 1e-300)
                          : x_scale;
    if (!p[i].fixed) F.free_index[F.nfree++] = i;
  }
  // A table force's scale: the largest start force (they share units).
  if (pb->backbone == SC_FIT_TABLE) {
    double fs = 1e-300;
    for (int i = 0; i < nparam; ++i)
      if (p[i].name[0] == 'f') fs = fmax(fs, fabs(p[i].value));
    for (int i = 0; i < nparam; ++i)
      if (p[i].name[0] == 'f') F.slot[i].scale = fs;
  }
  size_t maxn = 0;
  F.history_scale = calloc(pb->nhistories + 1, sizeof(double));
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    double s = 0, c = 0;
    for (size_t i = 0; i + 1 < d->n; ++i)
      if (d->t[i] >= d->t_from) s += d->f[i] * d->f[i], c += 1;
    F.history_scale[h] = c > 0 && s > 0 ? sqrt(s / c) : 1.0;
    if (d->n > maxn) maxn = d->n;
  }
  F.work_n = maxn;
  F.work_f = malloc((maxn + 1) * sizeof(double));
  F.work_v = malloc((maxn + 1) * sizeof(double));
  int m = (int)count_residuals(pb), n = F.nfree;
  double *u = malloc((size_t)n * sizeof *u);
  double *res = malloc((size_t)m * sizeof *res);
  double *fjac = malloc((size_t)m * (size_t)n * sizeof *fjac);
  double *diag = malloc((size_t)n * sizeof *diag);
  double *qtf = malloc((size_t)n * sizeof *qtf);
  double *wa = malloc((size_t)(3 * n + m) * sizeof *wa);
  int *ipvt = malloc((size_t)n * sizeof *ipvt);
  F.work_res = malloc(2 * (size_t)m * sizeof(double));
  F.work_u = malloc((size_t)n * sizeof(double));
  out->point_stiffness = calloc(pb->npoints + 1, sizeof(double));
  out->point_loss_deg = calloc(pb->npoints + 1, sizeof(double));
  out->point_res_k = calloc(pb->npoints + 1, sizeof(double));
  out->point_res_tg = calloc(pb->npoints + 1, sizeof(double));
  out->history_rms = calloc(pb->nhistories + 1, sizeof(double));
  out->history_f = calloc(pb->nhistories + 1, sizeof(double *));
  bool ok = F.work_res && F.work_u && F.history_scale && F.work_f && F.work_v && u && res && fjac &&
            diag && qtf && wa && ipvt && out->point_stiffness &&
            out->point_loss_deg && out->point_res_k && out->point_res_tg &&
            out->history_rms && out->history_f;
  for (size_t h = 0; ok && h < pb->nhistories; ++h) {
    out->history_f[h] = malloc(pb->histories[h].n * sizeof(double));
    ok = out->history_f[h] != NULL;
  }
  if (!ok) sc_error_set(err, "out of memory for the fit");
  // The start must be an element the law takes.
  if (ok) {
    ok = sc_fit_element(pb, p, nparam, &out->params, err);
    if (!ok) sc_error_prefix(err, "the start values");
    sc_curve_release(&out->params.curve);
  }
  // The data say little about omega_1 and omega_2 apart (they act alike
  // and only near the lowest frequencies), and from a single start the fit
  // can slide down their long valley to omega -> 0, where a log
  // parameter's gradient vanishes. Free omegas without a given start are
  // tried from 0.1, 1 and 10 times the 1 % default; the best fit wins.
  static const double kOmegaStarts[3] = {1.0, 0.1, 10.0};
  int omega_slot[2] = {-1, -1};
  for (int k = 0; k < 2; ++k) {
    int i = sc_fit_param_index(p, nparam, k == 0 ? "omega1" : "omega2");
    if (i >= 0 && !p[i].fixed && isnan(params[i].value)) omega_slot[k] = i;
  }
  int nstarts = omega_slot[0] >= 0 || omega_slot[1] >= 0 ? 3 : 1;
  double omega_base[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
    if (omega_slot[k] >= 0) omega_base[k] = p[omega_slot[k]].value;
  double *best_u = malloc((size_t)n * sizeof *best_u);
  double *best_fjac = malloc((size_t)m * (size_t)n * sizeof *best_fjac);
  int *best_ipvt = malloc((size_t)n * sizeof *best_ipvt);
  if (ok && !(best_u && best_fjac && best_ipvt)) {
    sc_error_set(err, "out of memory for the fit");
    ok = false;
  }
  double best_ssr = INFINITY;
  int best_info = 0;
  // Each start has its own budget (an LM iteration costs a Jacobian, n
  // evaluations, and one or two more).
  int budget = pb->max_evaluations > 0 ? pb->max_evaluations : 200 * (n + 2);
  int total = 0;
  bool any_converged = false;
  F.jacobian_step = kFitStep;
  for (int start = 0; ok && start < nstarts; ++start) {
    F.budget = budget;
    F.evaluations = 0;
    F.out_of_budget = false;
    for (int k = 0; k < 2; ++k)
      if (omega_slot[k] >= 0)
        p[omega_slot[k]].value = omega_base[k] * kOmegaStarts[start];
    for (int j = 0; j < n; ++j) {
      int i = F.free_index[j];
      u[j] = to_u(&F.slot[i], &p[i], p[i].value);
    }
    int nfev = 0, njev = 0;
    int info = __cminpack_func__(lmder)(
        lm_function, &F, m, n, u, res, fjac, m, kTolerance, kTolerance, 0.0,
        F.budget, diag, 1, 100.0, 0, &nfev, &njev, ipvt, qtf, wa, wa + n,
        wa + 2 * n, wa + 3 * n);
    if (F.failed && !F.out_of_budget) {
      sc_error_set(err, "evaluation %d: %s", F.evaluations, F.err.message);
      ok = false;
    } else if (info == 0) {
      sc_error_set(err, "MINPACK rejected the problem (lmder info 0)");
      ok = false;
    }
    total += F.evaluations;
    double ssr = 0;
    for (int i = 0; i < m; ++i) ssr += res[i] * res[i];
    bool converged = !F.out_of_budget && ((info >= 1 && info <= 4) || info >= 6);
    if (ok && isfinite(ssr) && ssr < best_ssr) {
      best_ssr = ssr;
      best_info = converged ? 1 : 5;
      any_converged = any_converged || converged;
      memcpy(best_u, u, (size_t)n * sizeof *u);
      memcpy(best_fjac, fjac, (size_t)m * (size_t)n * sizeof *fjac);
      memcpy(best_ipvt, ipvt, (size_t)n * sizeof *ipvt);
    }
  }
  if (ok && best_ssr == INFINITY) {
    sc_error_set(err, "no start gave finite residuals");
    ok = false;
  }
  (void)any_converged;
  if (ok) {
    out->evaluations = total;
    // The best start's verdict: 1-4 a tolerance met, 6-8 no progress
    // possible at round-off (converged as far as it can), 5 or a stop: its
    // evaluations ran out.
    out->converged = best_info == 1;
    memcpy(u, best_u, (size_t)n * sizeof *u);
    // A bounded parameter's u may have left [-pi/2, pi/2] (sin is
    // periodic): the same value there, for the intervals' walks.
    for (int j = 0; j < n; ++j)
      if (p[F.free_index[j]].lo > -INFINITY) u[j] = asin(sin(u[j]));
    memcpy(fjac, best_fjac, (size_t)m * (size_t)n * sizeof *fjac);
    memcpy(ipvt, best_ipvt, (size_t)n * sizeof *ipvt);
    for (int i = 0; i < m; ++i) res[i] = 0;
    if (ok) {
      apply_u(&F, u);
      double fsumsq = best_ssr;
      F.budget = INT_MAX; // the intervals' Jacobian is not the fit's
      F.jacobian_step = kIntervalStep;
      F.central = true;
      F.out_of_budget = false;
      confidence(&F, m, fsumsq, u, p);
      profile_rates(&F, m, fsumsq, u, p);
      for (int i = 0; i < nparam; ++i)
        if (p[i].fixed) p[i].ci_lo = p[i].ci_hi = p[i].value;
      ok = sc_fit_element(pb, p, nparam, &out->params, err) &&
           residuals(&F, &out->params, res, out);
      if (!ok && F.err.message[0]) *err = F.err;
      double sum = 0;
      for (int i = 0; i < m; ++i) sum += res[i] * res[i];
      out->rms = sqrt(sum / m);
      out->loss_slope = measured_loss_slope(pb);
      out->misfit = out->rms > SC_FIT_MISFIT;
    }
  }
  free(best_u);
  free(best_fjac);
  free(best_ipvt);
  free(F.work_res);
  free(F.work_u);
  free(F.history_scale);
  free(F.work_f);
  free(F.work_v);
  free(u);
  free(res);
  free(fjac);
  free(diag);
  free(qtf);
  free(wa);
  free(ipvt);
  if (!ok) sc_fit_result_free(pb, out);
  return ok;
}

void sc_fit_result_free(const scFitProblem *pb, scFitResult *r) {
  sc_curve_release(&r->params.curve);
  free(r->point_stiffness);
  free(r->point_loss_deg);
  free(r->point_res_k);
  free(r->point_res_tg);
  if (r->history_f)
    for (size_t h = 0; h < pb->nhistories; ++h) free(r->history_f[h]);
  free(r->history_f);
  free(r->history_rms);
  r->point_stiffness = r->point_loss_deg = NULL;
  r->point_res_k = r->point_res_tg = NULL;
  r->history_f = NULL;
  r->history_rms = NULL;
}
