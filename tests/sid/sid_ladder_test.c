// SC_SID_LADDER, the generalised Maxwell ladder (sid_ladder.h), on the law
// alone (imposed motion), and the two-tone comparison of issue 12
// (acceptance 5, imposed): a fundamental plus its 7th harmonic at 5 % and
// 30 % of its amplitude; the damping force split by least squares onto
// each tone's velocity gives each tone's dissipation per fundamental
// period, against the linear hysteretic reference (pi k tg X_1^2 for the
// fundamental, 7 pi k tg X_7^2 for the harmonic: seven cycles of it).
// - the fit: the loss modulus over k tg is 1 within 1 % over three decades
//   with 8 arms (within 5 % with 4 over two), every arm passive, and the
//   storage modulus grows as Kramers-Kronig says, (2 / pi) ln(w2 / w1)
//   over the band within 10 %;
// - imposed sine from rest: loop energy of cycles 10-100 within 1 % of
//   pi k tg X^2 at 1, 10, 100 and 1000 Hz (one band, 0.5 Hz .. 2 kHz);
// - two tones: the ladder, a linear law, gives each tone its own loss:
//   each within 5 % of its reference, the total within 5 %. The SID laws
//   are printed beside (one frequency estimate sqrt(|v / y|) on the whole
//   velocity over-damps the harmonic: docs/sid.md).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/sid.h"
#include "../test.h"
#include "imposed_sine.h"

static const double kK = 1e5;    // [N/m]
static const double kLoss = 0.2; // tg(phi)
static const double kX = 1e-3;   // amplitude [m]

static scSidParams ladder(double lo_hz, double hi_hz, int states) {
  scSidParams p = sc_sid_default(kK, kLoss, 2 * M_PI * lo_hz);
  p.omega2 = 2 * M_PI * hi_hz;
  p.scheme = SC_SID_LADDER;
  p.states = states;
  return p;
}

static void test_fit_is_flat_and_obeys_kramers_kronig(void) {
  struct { double lo, hi; int n; double tol; } c[] = {
      {1, 1000, 8, 0.01}, {1, 100, 4, 0.05}, {1, 100, 8, 0.01}};
  for (int k = 0; k < 3; ++k) {
    double r[SC_SID_LADDER_MAX], a[SC_SID_LADDER_MAX];
    double lo = 2 * M_PI * c[k].lo, hi = 2 * M_PI * c[k].hi;
    ENSURE(sc_sid_ladder_fit(lo, hi, c[k].n, r, a));
    double worst = 0, re_lo, re_hi, im;
    for (int i = 0; i < c[k].n; ++i) ENSURE(a[i] > 0);
    for (int g = 0; g <= 300; ++g) {
      double w = lo * pow(hi / lo, g / 300.0), re;
      sc_sid_ladder_modulus(r, a, c[k].n, w, &re, &im);
      worst = fmax(worst, fabs(im - 1));
    }
    sc_sid_ladder_modulus(r, a, c[k].n, lo, &re_lo, &im);
    sc_sid_ladder_modulus(r, a, c[k].n, hi, &re_hi, &im);
    double kk = 2 / M_PI * log(hi / lo);
    printf("  %g-%g Hz, %d arms: loss modulus within %.2f %%, storage "
           "rise %.3f (Kramers-Kronig %.3f) of k tg\n", c[k].lo, c[k].hi,
           c[k].n, 100 * worst, re_hi - re_lo, kk);
    ENSURE(worst <= c[k].tol);
    ENSURE(fabs((re_hi - re_lo) / kk - 1) <= 0.10);
  }
  double r[SC_SID_LADDER_MAX], a[SC_SID_LADDER_MAX];
  ENSURE(!sc_sid_ladder_fit(10, 10, 8, r, a));
  ENSURE(!sc_sid_ladder_fit(10, 100, 0, r, a));
  ENSURE(!sc_sid_ladder_fit(10, 100, SC_SID_LADDER_MAX + 1, r, a));
}

static void test_validation_names_the_band_and_states(void) {
  scError err = {{0}};
  scSidParams p = ladder(1, 1000, 8);
  ENSURE(sc_sid_validate(&p, &err));
  p.omega2 = p.omega1;
  ENSURE(!sc_sid_validate(&p, &err));
  ENSURE(strstr(err.message, "omega1 < omega2"));
  p = ladder(1, 1000, 0);
  ENSURE(!sc_sid_validate(&p, &err));
  ENSURE(strstr(err.message, "states"));
}

static void test_loop_energy_at_every_frequency(void) {
  scSidParams p = ladder(0.5, 2000, 8);
  for (double f = 1; f <= 1000; f *= 10) {
    double r[100], lo = 1e9, hi = -1e9;
    sid_imposed_cycles(&p, kK, kLoss, kX, f, 100, 0.0, r);
    for (int c = 9; c < 100; ++c) lo = fmin(lo, r[c]), hi = fmax(hi, r[c]);
    printf("  %6g Hz: cycles 10..100 %.4f..%.4f of pi k tg X^2\n", f, lo, hi);
    ENSURE(lo >= 0.99 && hi <= 1.01);
  }
}

typedef struct ToneSplit {
  double fundamental, harmonic, total; // each over its linear reference
} ToneSplit;

// Two tones imposed, 1 Hz and 7 Hz (harmonic amplitude `share` of the
// fundamental's), 60 periods; the split over periods 20-60.
static ToneSplit two_tones(const scSidParams *p, double share) {
  const double w = 2 * M_PI, x1 = kX, x7 = share * kX;
  const int per = 7000, skip = 20, periods = 60;
  const double dt = 1.0 / per;
  scSidState s = sc_sid_state_zero();
  double s11 = 0, s77 = 0, s17 = 0, b1 = 0, b7 = 0, e = 0, xp = 0, fp = 0;
  for (int c = 0; c < periods; ++c)
    for (int i = 0; i < per; ++i) {
      double t = (c * per + i + 1) * dt;
      double x = x1 * sin(w * t) + x7 * sin(7 * w * t);
      double v1 = x1 * w * cos(w * t), v7 = x7 * 7 * w * cos(7 * w * t);
      scSidForce f = sc_sid_step(p, &s, x, v1 + v7, dt);
      if (c >= skip) {
        s11 += v1 * v1, s77 += v7 * v7, s17 += v1 * v7;
        b1 += f.damping * v1, b7 += f.damping * v7;
        e += 0.5 * (f.damping + fp) * (x - xp);
      }
      xp = x;
      fp = f.damping;
    }
  // Viscous equivalents c_i of each tone; energy per fundamental period
  // c_i pi w_i X_i^2 times the tone's cycles in it (1 or 7).
  double det = s11 * s77 - s17 * s17;
  double c1 = (b1 * s77 - b7 * s17) / det, c7 = (b7 * s11 - b1 * s17) / det;
  double ref1 = M_PI * kK * kLoss * x1 * x1, ref7 = 7 * M_PI * kK * kLoss * x7 * x7;
  ToneSplit out = {c1 * M_PI * w * x1 * x1 / ref1,
                   7 * c7 * M_PI * 7 * w * x7 * x7 / ref7,
                   e / (periods - skip) / (ref1 + ref7)};
  return out;
}

static void test_two_tones_each_get_their_own_loss(void) {
  scSidParams lad = ladder(0.1, 100, 8);
  scSidParams paper = sc_sid_default(kK, kLoss, 2 * M_PI * 0.01);
  scSidParams rev = paper;
  rev.scheme = SC_SID_REVERSAL;
  const double shares[] = {0.05, 0.3};
  for (int k = 0; k < 2; ++k) {
    ToneSplit l = two_tones(&lad, shares[k]);
    ToneSplit q = two_tones(&paper, shares[k]);
    ToneSplit r = two_tones(&rev, shares[k]);
    printf("  7th at %2.0f %%: fundamental / harmonic / total of the linear "
           "reference: ladder %.3f / %.3f / %.3f, paper's law %.3f / %.3f / "
           "%.3f, reversal %.3f / %.3f / %.3f\n", 100 * shares[k],
           l.fundamental, l.harmonic, l.total, q.fundamental, q.harmonic,
           q.total, r.fundamental, r.harmonic, r.total);
    // The fit is flat within 1 % over the band; the rest is sampling.
    ENSURE(fabs(l.fundamental - 1) <= 0.05 && fabs(l.harmonic - 1) <= 0.05);
    ENSURE(fabs(l.total - 1) <= 0.05);
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_fit_is_flat_and_obeys_kramers_kronig, filter);
  RUN_TEST(test_validation_names_the_band_and_states, filter);
  RUN_TEST(test_loop_energy_at_every_frequency, filter);
  RUN_TEST(test_two_tones_each_get_their_own_loss, filter);
  TEST_MAIN_END();
}
