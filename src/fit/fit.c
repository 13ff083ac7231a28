// SID parameters from measured data by least squares through the rig's own
// simulation (fit.h, docs/fit.md): the checks, the solver's runs from the
// starts, the result. The free parameters are mapped to an unconstrained
// vector u (fit_params.c: log for positive ones, so the fit works in
// relative terms whatever the units) and MINPACK's lmder minimises the sum
// of squared relative residuals (fit_residual.c) over u.
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"

#include <cminpack.h>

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
    Kind k = fit_kind_of(q->name);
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
  size_t m = fit_count_residuals(pb);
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

bool sc_fit_run(const scFitProblem *pb, const scFitParam *params, int nparam,
                scFitResult *out, scError *err) {
  memset(out, 0, sizeof *out);
  if (!check_problem(pb, params, nparam, err)) return false;
  out->nparam = nparam;
  memcpy(out->param, params, (size_t)nparam * sizeof *params);
  scFitParam *p = out->param;
  fit_fill_starts(pb, p, nparam);

  Fit F;
  memset(&F, 0, sizeof F);
  F.pb = pb;
  F.p = p;
  F.np = nparam;
  double lo, hi;
  fit_data_range(pb, &lo, &hi);
  double x_scale = fmax(fmax(fabs(lo), fabs(hi)), 1e-12); // [m]
  for (int i = 0; i < nparam; ++i) {
    F.slot[i].kind = fit_kind_of(p[i].name);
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
  F.work_f = malloc((maxn + 1) * sizeof(double));
  F.work_v = malloc((maxn + 1) * sizeof(double));
  int m = (int)fit_count_residuals(pb), n = F.nfree;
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
  if (ok && !best_u) {
    sc_error_set(err, "out of memory for the fit");
    ok = false;
  }
  double best_ssr = INFINITY;
  bool best_converged = false;
  // Each start has its own budget (an LM iteration costs a Jacobian, n
  // evaluations, and one or two more).
  int budget = pb->max_evaluations > 0 ? pb->max_evaluations : 200 * (n + 2);
  int total = 0;
  F.jacobian_step = SC_FIT_STEP;
  for (int start = 0; ok && start < nstarts; ++start) {
    F.budget = budget;
    F.evaluations = 0;
    F.out_of_budget = false;
    for (int k = 0; k < 2; ++k)
      if (omega_slot[k] >= 0)
        p[omega_slot[k]].value = omega_base[k] * kOmegaStarts[start];
    for (int j = 0; j < n; ++j) {
      int i = F.free_index[j];
      u[j] = fit_to_u(&F.slot[i], &p[i], p[i].value);
    }
    int nfev = 0, njev = 0;
    int info = __cminpack_func__(lmder)(
        fit_lm_function, &F, m, n, u, res, fjac, m, SC_FIT_TOLERANCE, SC_FIT_TOLERANCE, 0.0,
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
      best_converged = converged;
      memcpy(best_u, u, (size_t)n * sizeof *u);
    }
  }
  if (ok && best_ssr == INFINITY) {
    sc_error_set(err, "no start gave finite residuals");
    ok = false;
  }
  if (ok) {
    out->evaluations = total;
    // The best start's verdict: 1-4 a tolerance met, 6-8 no progress
    // possible at round-off (converged as far as it can), 5 or a stop: its
    // evaluations ran out.
    out->converged = best_converged;
    memcpy(u, best_u, (size_t)n * sizeof *u);
    // A bounded parameter's u may have left [-pi/2, pi/2] (sin is
    // periodic): the same value there, for the intervals' walks.
    for (int j = 0; j < n; ++j)
      if (p[F.free_index[j]].lo > -INFINITY) u[j] = asin(sin(u[j]));
    if (ok) {
      fit_apply_u(&F, u);
      double fsumsq = best_ssr;
      fit_intervals(&F, m, fsumsq, u, p);
      for (int i = 0; i < nparam; ++i)
        if (p[i].fixed) p[i].ci_lo = p[i].ci_hi = p[i].value;
      ok = sc_fit_element(pb, p, nparam, &out->params, err) &&
           fit_residuals(&F, &out->params, res, out);
      if (!ok && F.err.message[0]) *err = F.err;
      double sum = 0;
      for (int i = 0; i < m; ++i) sum += res[i] * res[i];
      out->rms = sqrt(sum / m);
      out->loss_slope = measured_loss_slope(pb);
      out->misfit = out->rms > SC_FIT_MISFIT;
    }
  }
  free(best_u);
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
