// Excitation signals (see excitation.h).
#include "sidcar/excitation.h"

#include <math.h>

#include "sidcar/time_table.h"

static double table_value(const scSignal *s, double t, double *rate) {
  *rate = 0.0;
  if (s->n == 0) return s->mean;
  scTimeTable tab = {SC_INTERP_LINEAR, s->n, s->t, s->v};
  return sc_time_table_value(&tab, t, rate);
}

double sc_signal_value(const scSignal *s, double t, double *rate) {
  double unused;
  if (!rate) rate = &unused;
  *rate = 0.0;
  switch (s->kind) {
  case SC_SIGNAL_CONSTANT:
    return s->mean;
  case SC_SIGNAL_TABLE:
    return table_value(s, t, rate);
  case SC_SIGNAL_SINE:
  case SC_SIGNAL_SWEEP:
    break;
  }
  // Phase phi(t) and its rate 2 pi f(t); a sweep's frequency is linear in t.
  double phase, omega;
  if (s->kind == SC_SIGNAL_SWEEP && s->sweep_s > 0.0) {
    double tt = fmin(t, s->sweep_s);
    double df = (s->f1_hz - s->f0_hz) / s->sweep_s;
    phase = 2.0 * M_PI * (s->f0_hz * tt + 0.5 * df * tt * tt);
    double f = s->f0_hz + df * tt;
    if (t > s->sweep_s) phase += 2.0 * M_PI * s->f1_hz * (t - s->sweep_s);
    omega = 2.0 * M_PI * f;
  } else {
    phase = 2.0 * M_PI * s->f0_hz * t;
    omega = 2.0 * M_PI * s->f0_hz;
  }
  double r = 1.0, dr = 0.0;
  if (s->ramp_s > 0.0 && t < s->ramp_s) {
    r = t / s->ramp_s;
    dr = 1.0 / s->ramp_s;
  }
  *rate = s->amp * (dr * sin(phase) + r * omega * cos(phase));
  return s->mean + s->amp * r * sin(phase);
}
