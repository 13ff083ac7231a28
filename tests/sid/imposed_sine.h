// The loop energy of an imposed sine on one SID channel, cycle by cycle:
// shared by the law's tests (tests/sid/*_test.c).
#ifndef SIDCAR_TESTS_SID_IMPOSED_SINE_H
#define SIDCAR_TESTS_SID_IMPOSED_SINE_H

#include <math.h>

#include "sidcar/rig.h"
#include "sidcar/sid.h"

// x = offset + amp sin(2 pi f t) from rest, 400 samples a cycle: the loop
// energy of each cycle c (the closed polygon of f dx) over the linear
// hysteretic reference pi k tg X^2, into ratio[c], c < cycles.
static inline void sid_imposed_cycles(const scSidParams *p, double k,
                                      double loss, double amp, double f_hz,
                                      int cycles, double offset,
                                      double *ratio) {
  const int per = 400;
  const double w = 2 * M_PI * f_hz, dt = 1.0 / (f_hz * per);
  scSidState s = sc_sid_state_zero();
  double x_prev = offset, f_prev = sc_curve_force(&p->curve, offset);
  for (int c = 0; c < cycles; ++c) {
    double e = 0.0;
    for (int i = 0; i < per; ++i) {
      double t = (c * per + i + 1) * dt;
      double x = offset + amp * sin(w * t), v = amp * w * cos(w * t);
      double f = sc_sid_step(p, &s, x, v, dt).total;
      e += 0.5 * (f + f_prev) * (x - x_prev);
      x_prev = x;
      f_prev = f;
    }
    ratio[c] = e / (M_PI * k * loss * amp * amp);
  }
}

// The appendix's case (docs/rig.md: 20 Hz, 0.1 m, stops at 0.03 m, tg 0.4)
// on the rig with `scheme`: the loop energy [J] from 0.5 s, or NAN when
// the rig refuses it.
static inline double sid_appendix_loop_energy(scSidScheme scheme) {
  scRigSine g = {20.0, 0.1, 0.0, 0.5, 1.0, 4096.0};
  size_t n = sc_rig_sine_count(&g);
  static double t[8192], x[8192], v[8192], f[8192];
  if (n > 8192) return NAN;
  sc_rig_sine_fill(&g, t, x);
  scSidParams p = sc_sid_default(63165.468, 0.4, 0.2);
  p.omega2 = 1e-4;
  p.curve.compression = (scStop){true, 0.03, 2e6, 2.0};
  p.curve.rebound = p.curve.compression;
  p.scheme = scheme;
  scError err = {{0}};
  scRigSummary sum;
  if (!sc_sid_validate(&p, &err) || !sc_rig_drive(&p, t, x, n, v, f, NULL, &err) ||
      !sc_rig_analyze(&p, t, x, f, n, 0.5, g.freq_hz, &sum, &err))
    return NAN;
  return sum.loop_energy;
}

#endif
