// SC_SID_TRACKING, SID with its frequency tracked (docs/sid.md, "The
// tracking law"), on the law alone (imposed motion):
// - from rest, the loop energy of every cycle from the 10th to the 100th
//   is pi k tg X^2 within 1 % at 1, 10, 100 and 1000 Hz with one
//   parameter set (omega_1, the lowest frequency tracked, 1 % of 1 Hz);
// - on the appendix case it dissipates what the paper's law does, within
//   1 %;
// - the damping is odd in v whatever the mean of the motion (its sign is
//   v's at every step), and a motion about an offset, started from the
//   zero state (the mean unknown), has the centred motion's damping
//   within 1 % of k tg X after 15 cycles;
// - two tones: it is a one-frequency law, and the test says how much: the
//   fundamental's and the harmonic's dissipation are w1 / w_hat and
//   7 w1 / w_hat of their references, w_hat the estimate's fixed point.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/rig.h"
#include "sidcar/sid.h"
#include "../test.h"
#include "imposed_sine.h"

static const double kK = 1e5;    // [N/m]
static const double kLoss = 0.2; // tg(phi)
static const double kX = 1e-3;   // amplitude [m]

static scSidParams tracking(double omega1) {
  scSidParams p = sc_sid_default(kK, kLoss, omega1);
  p.scheme = SC_SID_TRACKING;
  return p;
}

static void test_loop_energy_at_every_frequency_from_rest(void) {
  scSidParams p = tracking(2 * M_PI * 0.01);
  for (double f = 1; f <= 1000; f *= 10) {
    double r[100], lo = 1e9, hi = -1e9;
    sid_imposed_cycles(&p, kK, kLoss, kX, f, 100, 0.0, r);
    for (int c = 9; c < 100; ++c) lo = fmin(lo, r[c]), hi = fmax(hi, r[c]);
    printf("  %6g Hz: cycle 1 %.4f, 4 %.4f, cycles 10..100 %.4f..%.4f of "
           "pi k tg X^2\n", f, r[0], r[3], lo, hi);
    // 400 samples a cycle bias the polygon's area by well under 0.5 %; the
    // start's constant part of y decays at 0.2 w (e^-12.6 by cycle 10).
    ENSURE(lo >= 0.99 && hi <= 1.01);
  }
}

static void test_appendix_case_against_the_paper(void) {
  double e[2] = {sid_appendix_loop_energy(SC_SID_PAPER),
                 sid_appendix_loop_energy(SC_SID_TRACKING)};
  ENSURE(isfinite(e[0]) && isfinite(e[1]));
  printf("  appendix case: loop energy paper %.2f J, tracking %.2f J "
         "(%.2f %%)\n", e[0], e[1], 100 * (e[1] / e[0] - 1));
  // Both are k_s tg X cos for one tone; the stops' secant k_s is the same.
  ENSURE_REL(e[1], e[0], 0.01);
}

static void test_mean_offset_does_not_feed_the_damping(void) {
  scSidParams p = tracking(2 * M_PI * 0.1);
  const double f_hz = 10, w = 2 * M_PI * f_hz, dt = 1.0 / (f_hz * 400);
  scSidState a = sc_sid_state_zero(), b = sc_sid_state_zero();
  double worst = 0.0;
  bool odd = true;
  for (int i = 1; i <= 20 * 400; ++i) { // 20 cycles
    double t = i * dt, x = kX * sin(w * t), v = kX * w * cos(w * t);
    double fa = sc_sid_step(&p, &a, x, v, dt).damping;
    double fb = sc_sid_step(&p, &b, x + 0.3 * kX, v, dt).damping;
    odd = odd && fb * v >= 0.0 && fa * v >= 0.0;
    if (t > 15 / f_hz) worst = fmax(worst, fabs(fa - fb));
  }
  worst /= kK * kLoss * kX;
  printf("  mean offset 0.3 X from the zero state: largest damping "
         "difference after 15 cycles %.2g of k tg X; sign of v kept: %s\n",
         worst, odd ? "yes" : "no");
  // The offset reaches only the running mean (rate 0.05 w) and, through
  // y, the estimate; the damping k tg v / w_hat keeps v's sign, so no
  // asymmetry can feed a mean back (the paper's instability). y's share
  // of the offset, about (2 X)^2 e^(-0.1 w t) in <y^2> against X^2 / 2,
  // is under 1e-3 of it by cycle 15: w_hat within 0.03 %.
  ENSURE(odd);
  ENSURE(worst <= 0.01);
}

// x = sin(w t) + a sin(7 w t) imposed (X1 = 1 mm, 7000 samples a period,
// periods 20..60): each tone's dissipation over its linear hysteretic
// reference, by least squares of the damping force on the tones'
// velocities.
static void two_tones(double a, double *fund, double *harm) {
  scSidParams p = tracking(2 * M_PI * 0.01);
  const double w = 2 * M_PI, dt = 1.0 / 7000;
  scSidState s = sc_sid_state_zero();
  double s11 = 0, s77 = 0, s17 = 0, b1 = 0, b7 = 0;
  for (long i = 1; i <= 60L * 7000; ++i) {
    double t = i * dt;
    double x = kX * (sin(w * t) + a * sin(7 * w * t));
    double v1 = kX * w * cos(w * t), v7 = kX * a * 7 * w * cos(7 * w * t);
    double fd = sc_sid_step(&p, &s, x, v1 + v7, dt).damping;
    if (i > 20L * 7000) {
      s11 += v1 * v1, s77 += v7 * v7, s17 += v1 * v7;
      b1 += fd * v1, b7 += fd * v7;
    }
  }
  double det = s11 * s77 - s17 * s17;
  double c1 = (b1 * s77 - b7 * s17) / det, c7 = (b7 * s11 - b1 * s17) / det;
  // A viscous c on tone i dissipates pi c w_i X_i^2 a cycle of it; the
  // reference is pi k tg X_i^2.
  *fund = c1 * w / (kK * kLoss);
  *harm = c7 * 7 * w / (kK * kLoss);
}

static void test_two_tones_one_frequency(void) {
  const double amps[2] = {0.05, 0.3};
  for (int i = 0; i < 2; ++i) {
    double f1, f7, a = amps[i];
    two_tones(a, &f1, &f7);
    // The estimate's fixed point: <v^2> / <y^2> of the two tones,
    // w_hat / w1 = ((1 + 49 a^2) / (1 + a^2 / 49))^(1/4); the damping
    // k tg v / w_hat gives tone i the share w_i / w_hat.
    double ratio = pow((1 + 49 * a * a) / (1 + a * a / 49), 0.25);
    printf("  7th harmonic at %.0f %%: fundamental %.3f, harmonic %.3f of "
           "their references (one frequency w_hat = %.3f w1: %.3f, "
           "%.3f)\n", 100 * a, f1, f7, ratio, 1 / ratio, 7 / ratio);
    // Within 3 %: the means ripple and the estimate's bias factor is
    // for one tone.
    ENSURE_REL(f1, 1 / ratio, 0.03);
    ENSURE_REL(f7, 7 / ratio, 0.03);
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_loop_energy_at_every_frequency_from_rest, filter);
  RUN_TEST(test_appendix_case_against_the_paper, filter);
  RUN_TEST(test_mean_offset_does_not_feed_the_damping, filter);
  RUN_TEST(test_two_tones_one_frequency, filter);
  TEST_MAIN_END();
}
