// The generalised Maxwell ladder (sid_ladder.h): fit, modulus, step.
#include "sidcar/sid_ladder.h"

#include <math.h>
#include <stddef.h>

// Least-squares grid over the band: points per e-fold of frequency.
static const int kGridPerE = 20;
// Margins tried [e-folds]: the rates span the band widened by this on
// each side (a wider span flattens the band's edges, too wide wastes arms).
static const double kMargins[] = {0.0, 0.25, 0.5, 0.75, 1.0};

static double loss_of_arm(double w, double r) { return w * r / (w * w + r * r); }

void sc_sid_ladder_modulus(const double rate[], const double weight[], int n,
                           double w, double *re, double *im) {
  double a = 0.0, b = 0.0;
  for (int i = 0; i < n; ++i) {
    double d = w * w + rate[i] * rate[i];
    a += weight[i] * w * w / d;
    b += weight[i] * w * rate[i] / d;
  }
  *re = a;
  *im = b;
}

// Solves the n x n normal equations m x = rhs (symmetric positive
// definite) by Gaussian elimination; false when singular.
static bool solve(int n, double m[][SC_SID_LADDER_MAX + 1], double *x) {
  for (int c = 0; c < n; ++c) {
    if (!(fabs(m[c][c]) > 1e-300)) return false;
    for (int r = c + 1; r < n; ++r) {
      double f = m[r][c] / m[c][c];
      for (int k = c; k <= n; ++k) m[r][k] -= f * m[c][k];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = m[i][n];
    for (int j = i + 1; j < n; ++j) s -= m[i][j] * x[j];
    x[i] = s / m[i][i];
  }
  return true;
}

// Fits the weights for rates spread over the band widened by margin;
// returns the worst |im - 1| over the grid, or INFINITY when a weight is
// not positive (an active arm) or the system is singular.
static double fit_with_margin(double lo, double hi, int n, double margin,
                              double *rate, double *weight) {
  double l0 = log(lo) - margin, l1 = log(hi) + margin;
  for (int i = 0; i < n; ++i)
    rate[i] = exp(n == 1 ? 0.5 * (l0 + l1) : l0 + (l1 - l0) * i / (n - 1));
  int grid = 1 + (int)ceil(kGridPerE * log(hi / lo));
  double m[SC_SID_LADDER_MAX][SC_SID_LADDER_MAX + 1] = {{0}};
  for (int g = 0; g < grid; ++g) {
    double w = exp(log(lo) + log(hi / lo) * g / (grid - 1));
    for (int i = 0; i < n; ++i) {
      double li = loss_of_arm(w, rate[i]);
      for (int j = 0; j < n; ++j) m[i][j] += li * loss_of_arm(w, rate[j]);
      m[i][n] += li;
    }
  }
  if (!solve(n, m, weight)) return INFINITY;
  for (int i = 0; i < n; ++i)
    if (!(weight[i] > 0.0)) return INFINITY;
  double worst = 0.0;
  for (int g = 0; g < grid; ++g) {
    double w = exp(log(lo) + log(hi / lo) * g / (grid - 1)), re, im;
    sc_sid_ladder_modulus(rate, weight, n, w, &re, &im);
    worst = fmax(worst, fabs(im - 1.0));
  }
  return worst;
}

bool sc_sid_ladder_fit(double lo, double hi, int n, double rate[],
                       double weight[]) {
  if (!(lo > 0.0) || !(hi > lo) || !isfinite(hi) || n < 1 ||
      n > SC_SID_LADDER_MAX)
    return false;
  double best = INFINITY, r[SC_SID_LADDER_MAX], a[SC_SID_LADDER_MAX];
  for (size_t k = 0; k < sizeof kMargins / sizeof kMargins[0]; ++k) {
    double err = fit_with_margin(lo, hi, n, kMargins[k], r, a);
    if (err < best) {
      best = err;
      for (int i = 0; i < n; ++i) rate[i] = r[i], weight[i] = a[i];
    }
  }
  return isfinite(best);
}

double sc_sid_ladder_step(const double weight[], const double e[],
                          const double g[], int n, double u[], double x,
                          double v) {
  // du/dt = r (x(t) - u) with x(t) = x - v (dt - t) over the step:
  // u(dt) = e u + (1 - e) x + g v.
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    u[i] = e[i] * u[i] + (1.0 - e[i]) * x + g[i] * v;
    sum += weight[i] * (x - u[i]);
  }
  return sum;
}
