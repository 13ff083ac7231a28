// The 95 % intervals of the fitted parameters (docs/fit.md): linearised
// from the Jacobian at the solution, the rates by the profile of the sum
// of squares.
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"

#include <cminpack.h>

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
            fit_lm_function(F, m, n, u, F->work_res, J, m, 2) == 0;
  fit_apply_u(F, u); // the differences moved the values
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
    double a = fit_from_u(&F->slot[i], q, u[j] - t95(m - n) * sd);
    double b = fit_from_u(&F->slot[i], q, u[j] + t95(m - n) * sd);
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
  G.jacobian_step = SC_FIT_STEP;
  G.budget = 100 * (F->nfree + 2);
  G.evaluations = 0;
  G.out_of_budget = false;
  scFitParam held[SC_FIT_MAX_PARAMS];
  memcpy(held, F->p, (size_t)F->np * sizeof *held);
  G.p = held;
  int target = F->free_index[j];
  held[target].value = fit_from_u(&F->slot[target], &held[target], uj);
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
          fit_lm_function, &G, m, n, v, res, fjac, m, SC_FIT_TOLERANCE, SC_FIT_TOLERANCE, 0.0,
          G.budget, wa, 1, 100.0, 0, &nfev, &njev, ipvt, wa + n, wa + 2 * n,
          wa + 3 * n, wa + 4 * n, wa + 5 * n);
    else
      info = fit_evaluate(&G, m, v, res) ? 1 : -1;
    if (info > 0 || G.out_of_budget) {
      fit_evaluate(&G, m, v, res); // the residuals at the last accepted point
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
    double lin = fabs(fit_to_u(&F->slot[i], &out[i], out[i].ci_hi) - u[j]);
    double step = fmax(isfinite(lin) ? 0.5 * lin : 0.05, 0.05);
    double a = profile_end(F, m, j, u, step, -1, target);
    double b = profile_end(F, m, j, u, step, +1, target);
    out[i].ci_lo = isfinite(a) ? fit_from_u(&F->slot[i], &out[i], a) : 0.0;
    out[i].ci_hi = isfinite(b) ? fit_from_u(&F->slot[i], &out[i], b) : INFINITY;
    out[i].ci_lo = fmin(out[i].ci_lo, out[i].value);
    out[i].ci_hi = fmax(out[i].ci_hi, out[i].value);
    out[i].identifiability =
        out[i].ci_hi > 2.0 * out[i].ci_lo ? 1 : 0;
  }
  fit_apply_u(F, u);
}

void fit_intervals(Fit *F, int m, double fsumsq, const double *u,
                   scFitParam *out) {
  F->budget = INT_MAX; // the intervals' Jacobian is not the fit's
  F->out_of_budget = false;
  F->jacobian_step = SC_FIT_INTERVAL_STEP;
  F->central = true;
  confidence(F, m, fsumsq, u, out);
  profile_rates(F, m, fsumsq, u, out);
}
