// The virtual test rig: imposed displacement in, force and cycle facts out.
#include "sidcar/rig.h"

#include <complex.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

size_t sc_rig_sine_count(const scRigSine *g) {
  double n = round(g->duration_s * g->rate_hz);
  return n > 0.0 ? (size_t)n : 0;
}

void sc_rig_sine_fill(const scRigSine *g, double *t, double *x) {
  size_t n = sc_rig_sine_count(g);
  for (size_t i = 0; i < n; ++i) {
    double ti = (double)(i + 1) / g->rate_hz;
    double ramp = (g->ramp_s > 0.0 && ti < g->ramp_s) ? ti / g->ramp_s : 1.0;
    t[i] = ti;
    // The appendix's operation order: sin((2 pi t) f).
    x[i] = g->offset + g->amplitude * sin(2.0 * M_PI * ti * g->freq_hz) * ramp;
  }
}

bool sc_rig_drive(const scSidParams *p, const double *t, const double *x,
                  size_t n, double *v, double *f, double *y, scError *err) {
  if (!sc_sid_validate(p, err)) return false;
  if (n < 2) {
    sc_error_set(err, "the rig needs at least 2 samples, got %zu", n);
    return false;
  }
  scSidState s = sc_sid_state_zero();
  for (size_t i = 0; i + 1 < n; ++i) {
    double dt = t[i + 1] - t[i];
    if (!(dt > 0.0)) {
      sc_error_set(err, "sample %zu: time %.17g is not after %.17g", i + 2,
                   t[i + 1], t[i]);
      return false;
    }
    v[i] = (x[i + 1] - x[i]) / dt;
    f[i] = sc_sid_step(p, &s, x[i], v[i], dt).total;
    if (y) y[i] = s.y;
  }
  return true;
}

// Least-squares fit y ~ c0 + a cos(w t) + b sin(w t) over samples
// [lo, hi); returns the complex amplitude a - j b (y = Re(A e^{j w t})).
// Unlike a plain DFT it does not leak the mean into the harmonic when the
// window is whole cycles only to a sample. With `curve`, y is spl(y).
static double complex first_harmonic(const double *t, const double *y,
                                     size_t lo, size_t hi, double w,
                                     const scCurve *curve) {
  // Normal equations M p = r for p = (c0, a, b).
  double m[3][3] = {{0}}, r[3] = {0};
  for (size_t i = lo; i < hi; ++i) {
    double b[3] = {1.0, cos(w * t[i]), sin(w * t[i])};
    double yi = curve ? sc_curve_force(curve, y[i]) : y[i];
    for (int j = 0; j < 3; ++j) {
      r[j] += b[j] * yi;
      for (int k = 0; k < 3; ++k) m[j][k] += b[j] * b[k];
    }
  }
  // Gaussian elimination; M is symmetric positive definite.
  for (int c = 0; c < 3; ++c) {
    for (int row = c + 1; row < 3; ++row) {
      double q = m[row][c] / m[c][c];
      for (int k = c; k < 3; ++k) m[row][k] -= q * m[c][k];
      r[row] -= q * r[c];
    }
  }
  double pb = r[2] / m[2][2];
  double pa = (r[1] - m[1][2] * pb) / m[1][1];
  return pa - I * pb;
}

static double degrees(double rad) { return rad * 180.0 / M_PI; }

bool sc_rig_analyze(const scSidParams *p, const double *t, const double *x,
                    const double *f, size_t n, double t_from,
                    double frequency_hz, scRigSummary *out, scError *err) {
  memset(out, 0, sizeof *out);
  size_t first = 0;
  while (first + 1 < n && t[first] < t_from) ++first;
  if (first + 2 >= n) {
    sc_error_set(err, "no samples to analyse after t = %g s", t_from);
    return false;
  }
  double mean = 0.0;
  for (size_t i = first; i < n; ++i) mean += x[i];
  mean /= (double)(n - first);

  // Upward crossings of the mean: cycle boundaries at the sample after.
  size_t b_first = 0, b_last = 0, crossings = 0;
  // (f has n-1 values and the loop integral needs f[b_last].)
  for (size_t i = first; i + 2 < n; ++i) {
    if (x[i] - mean < 0.0 && x[i + 1] - mean >= 0.0) {
      if (crossings == 0) b_first = i + 1;
      b_last = i + 1;
      ++crossings;
    }
  }
  if (crossings < 2) {
    sc_error_set(err, "fewer than one whole cycle after t = %g s", t_from);
    return false;
  }
  size_t cycles = crossings - 1;
  double span = t[b_last] - t[b_first];
  double hz = frequency_hz > 0.0 ? frequency_hz : (double)cycles / span;
  double w = 2.0 * M_PI * hz;

  double xmin = x[b_first], xmax = x[b_first], work = 0.0, xsum = 0.0;
  for (size_t i = b_first; i < b_last; ++i) {
    // The loop area of the polyline (x, f): the trapezoid rule integrates
    // the elastic part of a closed loop to zero, a left-point sum would
    // leave -k sum(dx^2)/2 per cycle, an error that grows with frequency.
    work += 0.5 * (f[i] + f[i + 1]) * (x[i + 1] - x[i]);
    xsum += x[i];
    if (x[i] < xmin) xmin = x[i];
    if (x[i] > xmax) xmax = x[i];
  }
  // Close the polygon from the last point back to the first: the window is
  // whole cycles only to a sample, and the area of a closed polygon does
  // not depend on offsets of x or f (a preload would otherwise leak in).
  work += 0.5 * (f[b_last] + f[b_first]) * (x[b_first] - x[b_last]);
  double xmean = xsum / (double)(b_last - b_first);
  double complex x1 = first_harmonic(t, x, b_first, b_last, w, NULL);
  double complex f1 = first_harmonic(t, f, b_first, b_last, w, NULL);
  double complex s1 = first_harmonic(t, x, b_first, b_last, w, &p->curve);
  double complex kstar = f1 / x1;

  out->cycles = cycles;
  out->t_begin = t[b_first];
  out->t_end = t[b_last];
  out->frequency_hz = hz;
  out->mean = xmean;
  out->amplitude = 0.5 * (xmax - xmin);
  out->loop_energy = work / (double)cycles;
  out->dynamic_stiffness = cabs(kstar);
  out->loss_angle_deg = degrees(carg(kstar));
  double k = creal(s1 / x1);
  out->isd_stiffness = k;
  out->isd_loop_energy = M_PI * k * p->loss * out->amplitude * out->amplitude;
  out->isd_dynamic_stiffness = k * sqrt(1.0 + p->loss * p->loss);
  out->isd_loss_angle_deg = degrees(atan(p->loss));
  return true;
}

// The state after one period of x (samples_per_cycle steps) from s.
static scSidState one_period(const scSidParams *p, scSidState s,
                             const double *x, int samples, double dt) {
  for (int i = 0; i < samples; ++i)
    sc_sid_step(p, &s, x[i], (x[i + 1] - x[i]) / dt, dt);
  return s;
}

// Puts s (settled at the preload) on the steady cycle of x: with the
// element time "for ever" the step is affine in (y, z), so one period maps
// s to A s + b, and three periods (from s and from s moved along y and
// along z) give A and the fixed point s* = s + (I - A)^-1 (P(s) - s). No
// fixed point (omega_1 or omega_2 = 0: an eigenvalue 1) keeps s.
static void periodic_start(const scSidParams *p, const double *x,
                           int samples, double dt, scSidState *s) {
  double scale = 0.0; // [m s]: the size of y and z
  for (int i = 0; i < samples; ++i) scale = fmax(scale, fabs(x[i]) * dt);
  scale = fmax(scale * samples, 1e-12);
  scSidState p0 = one_period(p, *s, x, samples, dt);
  scSidState sy = *s, sz = *s;
  sy.y += scale;
  sz.z += scale;
  scSidState py = one_period(p, sy, x, samples, dt);
  scSidState pz = one_period(p, sz, x, samples, dt);
  // I - A, columns (y, z); r = P(s) - s.
  double a11 = 1.0 - (py.y - p0.y) / scale, a12 = -(pz.y - p0.y) / scale;
  double a21 = -(py.z - p0.z) / scale, a22 = 1.0 - (pz.z - p0.z) / scale;
  double r1 = p0.y - s->y, r2 = p0.z - s->z;
  double det = a11 * a22 - a12 * a21;
  if (!(fabs(det) > 1e-12) || !isfinite(det)) return;
  s->y += (a22 * r1 - a12 * r2) / det;
  s->z += (a11 * r2 - a21 * r1) / det;
}

bool sc_rig_steady(const scSidParams *p, double freq_hz, double amplitude,
                   double preload, int samples_per_cycle, int cycles,
                   scRigSummary *out, scError *err) {
  if (!sc_sid_validate(p, err)) return false;
  if (!(freq_hz > 0.0) || !(amplitude > 0.0) || !isfinite(preload) ||
      samples_per_cycle < 16 || cycles < 2) {
    sc_error_set(err, "steady sine test: needs frequency > 0, amplitude > "
                      "0, a finite preload, >= 16 samples a cycle, >= 2 "
                      "cycles (got %g Hz, %g m, %g m, %d, %d)",
                 freq_hz, amplitude, preload, samples_per_cycle, cycles);
    return false;
  }
  size_t n = (size_t)samples_per_cycle * (size_t)cycles + 1;
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
  double *f = malloc(n * sizeof *f);
  bool ok = t && x && f;
  if (!ok) sc_error_set(err, "steady sine test: out of memory");
  double w = 2.0 * M_PI * freq_hz; // [rad/s]
  double dt = 1.0 / (freq_hz * samples_per_cycle); // [s]
  for (size_t i = 0; ok && i < n; ++i) {
    t[i] = (double)i * dt;
    x[i] = preload + amplitude * cos(w * t[i]);
  }
  scSidState s = sc_sid_state_settled(p, preload);
  if (ok && (p->scheme == SC_SID_EXACT || p->scheme == SC_SID_PAPER))
    periodic_start(p, x, samples_per_cycle, dt, &s);
  for (size_t i = 0; ok && i + 1 < n; ++i) {
    double v = (x[i + 1] - x[i]) / dt;
    f[i] = sc_sid_step(p, &s, x[i], v, dt).total;
  }
  if (ok)
    ok = sc_rig_analyze(p, t, x, f, n, 1.0 / freq_hz, freq_hz, out, err);
  free(t);
  free(x);
  free(f);
  return ok;
}
