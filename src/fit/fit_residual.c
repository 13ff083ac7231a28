// The residuals of an element against the data, and MINPACK's callback.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"

#include "sidcar/rig.h"

size_t fit_count_residuals(const scFitProblem *pb) {
  size_t m = 2 * pb->npoints;
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    for (size_t i = 0; i + 1 < d->n; ++i) m += d->t[i] >= d->t_from;
  }
  return m;
}

// The residuals of the element `e`: points first, then history samples.
// Fills the fitted values in r when not NULL.
bool fit_residuals(Fit *F, const scSidParams *e, double *res,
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

void fit_apply_u(Fit *F, const double *u) {
  for (int j = 0; j < F->nfree; ++j) {
    int i = F->free_index[j];
    F->p[i].value = fit_from_u(&F->slot[i], &F->p[i], u[j]);
  }
}

// The residuals at u; false stops the fit (F->failed).
bool fit_evaluate(Fit *F, int m, const double *u, double *res) {
  if (F->evaluations >= F->budget) {
    F->out_of_budget = true;
    return false;
  }
  ++F->evaluations;
  fit_apply_u(F, u);
  scSidParams e;
  if (!sc_fit_element(F->pb, F->p, F->np, &e, &F->err)) {
    // A table whose forces went non-monotone where the law needs them is
    // a bad step, not a bad problem: push MINPACK back.
    for (int i = 0; i < m; ++i) res[i] = 1e3;
    return true;
  }
  F->nonfinite = false;
  bool ok = fit_residuals(F, &e, res, NULL);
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
int fit_lm_function(void *ctx, int m, int n, const double *u, double *res,
                       double *fjac, int ldfjac, int iflag) {
  Fit *F = ctx;
  if (iflag == 0) return 0; // nprint = 0: never asked
  if (iflag == 1) return fit_evaluate(F, m, u, res) ? 0 : -1;
  // Forward differences from u (the fit), or central ones about it (the
  // intervals: base is then the step back).
  double *base = F->work_res, *step = F->work_res + m;
  double *uu = F->work_u;
  if (!F->central && !fit_evaluate(F, m, u, base)) return -1;
  for (int j = 0; j < n; ++j) {
    double h = F->jacobian_step * fmax(1.0, fabs(u[j]));
    memcpy(uu, u, (size_t)n * sizeof *uu);
    uu[j] = u[j] + h;
    double span = uu[j] - u[j]; // the step as represented
    if (!fit_evaluate(F, m, uu, step)) return -1;
    if (F->central) {
      uu[j] = u[j] - h;
      span = (u[j] + h) - uu[j];
      if (!fit_evaluate(F, m, uu, base)) return -1;
    }
    for (int i = 0; i < m; ++i)
      fjac[(size_t)j * (size_t)ldfjac + (size_t)i] = (step[i] - base[i]) / span;
  }
  return 0;
}
