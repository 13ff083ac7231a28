// The loop energy of an imposed sine on one SID channel, cycle by cycle:
// shared by the law's tests (tests/sid/*_test.c).
#ifndef SIDCAR_TESTS_SID_IMPOSED_SINE_H
#define SIDCAR_TESTS_SID_IMPOSED_SINE_H

#include <math.h>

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

#endif
