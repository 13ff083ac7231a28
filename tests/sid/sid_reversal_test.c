// SC_SID_REVERSAL, the strain integral restarted at major reversals
// (docs/sid.md, "SID in free motion"), on the law alone (imposed motion):
// - from rest, the loop energy of every cycle from the 10th to the 100th
//   is pi k tg X^2 within 1 % at 1, 10, 100 and 1000 Hz with one
//   parameter set (the paper's law, omega_1 = omega_2 = 1 % of 1 Hz,
//   printed beside: it needs about 5 / omega_1 to get there);
// - on the appendix case it dissipates what the paper's law does, within
//   1 %;
// - the linearised argument: a mean offset of the motion does not change
//   the damping force once three reversals are known (the mean is taken
//   from them), so no mean can feed the damping (the paper's instability).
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

static void test_loop_energy_at_every_frequency_from_rest(void) {
  scSidParams rev = sc_sid_default(kK, kLoss, 2 * M_PI * 0.01);
  rev.scheme = SC_SID_REVERSAL;
  scSidParams paper = rev;
  paper.scheme = SC_SID_EXACT;
  for (double f = 1; f <= 1000; f *= 10) {
    double r[100], q[100], lo = 1e9, hi = -1e9, plo = 1e9, phi = -1e9;
    sid_imposed_cycles(&rev, kK, kLoss, kX, f, 100, 0.0, r);
    sid_imposed_cycles(&paper, kK, kLoss, kX, f, 100, 0.0, q);
    for (int c = 9; c < 100; ++c) {
      lo = fmin(lo, r[c]), hi = fmax(hi, r[c]);
      plo = fmin(plo, q[c]), phi = fmax(phi, q[c]);
    }
    printf("  %6g Hz: cycles 10..100 reversal %.4f..%.4f, paper (omega 1 %% "
           "of 1 Hz) %.3f..%.3f of pi k tg X^2\n", f, lo, hi, plo, phi);
    // Sampled at 400 a cycle: the polygon and the forward-held x bias the
    // area by well under 0.5 %; the law's own error is the rest.
    ENSURE(lo >= 0.99 && hi <= 1.01);
  }
}

static void test_appendix_case_against_the_paper(void) {
  double e[2] = {sid_appendix_loop_energy(SC_SID_PAPER),
                 sid_appendix_loop_energy(SC_SID_REVERSAL)};
  ENSURE(isfinite(e[0]) && isfinite(e[1]));
  printf("  appendix case: loop energy paper %.2f J, reversal %.2f J (%.2f %%)\n",
         e[0], e[1], 100 * (e[1] / e[0] - 1));
  ENSURE_REL(e[1], e[0], 0.01);
}

// A mean offset of the motion (x = d + X sin) gives the same damping force
// once three reversals are known: the mean is measured, not integrated.
static double offset_effect(scSidScheme scheme) {
  scSidParams p = sc_sid_default(kK, kLoss, 2 * M_PI * 0.1);
  p.scheme = scheme;
  const double f_hz = 10, w = 2 * M_PI * f_hz, dt = 1.0 / (f_hz * 400);
  scSidState a = sc_sid_state_zero(), b = sc_sid_state_settled(&p, 0.3 * kX);
  double worst = 0.0;
  for (int i = 1; i <= 4000; ++i) { // 10 cycles
    double t = i * dt, x = kX * sin(w * t), v = kX * w * cos(w * t);
    double fa = sc_sid_step(&p, &a, x, v, dt).damping;
    double fb = sc_sid_step(&p, &b, x + 0.3 * kX, v, dt).damping;
    if (t > 2.0 / f_hz) worst = fmax(worst, fabs(fa - fb));
  }
  return worst / (kK * kLoss * kX);
}

static void test_mean_offset_does_not_feed_the_damping(void) {
  double rev = offset_effect(SC_SID_REVERSAL), paper = offset_effect(SC_SID_EXACT);
  printf("  mean offset 0.3 X (settled there): largest damping difference "
         "after 2 cycles, over k tg X: reversal %.2g, paper %.2g\n", rev,
         paper);
  // Reversal: the same motion about another mean is the same loop, but for
  // the bookkeeping's round-off (measured 5e-10). The paper's law, settled
  // at the offset, differs by its start transient's constant part of y.
  ENSURE(rev <= 1e-6);
  ENSURE(paper > 1e-2);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_loop_energy_at_every_frequency_from_rest, filter);
  RUN_TEST(test_appendix_case_against_the_paper, filter);
  RUN_TEST(test_mean_offset_does_not_feed_the_damping, filter);
  TEST_MAIN_END();
}
