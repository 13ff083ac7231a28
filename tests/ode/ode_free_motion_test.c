// SC_SID_REVERSAL and SC_SID_TRACKING in free motion on ODE (issue 12's
// acceptance 2 and 4; docs/sid.md, "SID in free motion"): a 1 kg mass on
// a slider with a linear SID mount, tg(phi) = 0.2, each test run with
// both laws.
// - Forced at its natural frequency by F0 sin(omega t), from rest: the
//   complex stiffness k (1 + j tg) gives the amplitude F0 / (k tg). Steady
//   within 2 % over cycles 50-400 and no 10-cycle window more than 1 %
//   from another, with omega_1 = omega_2 = 1 % and 2 % of omega (where the
//   paper's law wanders: ode_forced_response_test; here they are ignored).
// - Free decay at 5, 20 and 80 Hz, released from a deflection with the
//   zero state and settled at rest then pulled: the ratio of successive
//   peaks stays within 5 % of the first cycle's over 15 cycles, and
//   within 0.85-1.0 of exp(-pi tg) (a hysteretic element's decay).
#include <ode/ode.h>
#include <stdlib.h>

#include "ode_util.h"
#include "sidcar/ode_sid.h"
#include "test.h"

static const double kMass = 1.0;   // [kg]
static const double kLoss = 0.2;   // tg(phi)
static const double kForce = 1.0;  // F0 [N]
static const double kRelease = 0.01; // [m]
static const double kStepsPerCycle = 2000.0;
static const scSidScheme kLaws[] = {SC_SID_REVERSAL, SC_SID_TRACKING};


// Amplitude (max - min) / 2 of each 10-cycle window, over F0 / (k tg).
static void run_resonance(scSidScheme law, double loss, double f_hz,
                          double fraction, int nwin, double *amp) {
  const double w = 2.0 * M_PI * f_hz, k = kMass * w * w;
  const double dt = 1.0 / (kStepsPerCycle * f_hz);
  Slider1 s = slider1_create(kMass);
  scSidParams p = sc_sid_default(k, loss, fraction * w);
  p.scheme = law;
  scOdeAxisSid e;
  scError err = {{0}};
  ENSURE(sc_ode_axis_sid_init(&e, s.joint, &p, 0.0, &err));
  SineForce drive = {s.body, kForce, w, 0.0};
  scForceRegistry *reg = sc_force_registry_create();
  sc_force_registry_add(reg, "drive", sine_force_apply, &drive, NULL, 0, NULL,
                        NULL);
  sc_force_registry_add_axis_sid(reg, "mount", &e);
  for (int j = 0; j < nwin; ++j) {
    double lo = INFINITY, hi = -INFINITY;
    for (long i = 0; i < (long)(10 * kStepsPerCycle); ++i) {
      sc_force_registry_apply(reg, dt);
      dWorldStep(s.world, dt);
      double x = dJointGetSliderPosition(s.joint);
      lo = fmin(lo, x);
      hi = fmax(hi, x);
    }
    amp[j] = 0.5 * (hi - lo) / (kForce / (k * loss));
  }
  sc_force_registry_destroy(reg);
  slider1_destroy(&s);
}

static void test_resonance_is_steady_at_f0_over_k_tg(void) {
  const double fractions[] = {0.01, 0.02};
  for (int l = 0; l < 2; ++l)
  for (int f = 0; f < 2; ++f) {
    enum { kWin = 40 };
    double amp[kWin], lo = INFINITY, hi = -INFINITY;
    run_resonance(kLaws[l], kLoss, 10.0, fractions[f], kWin, amp);
    for (int j = 5; j < kWin; ++j) lo = fmin(lo, amp[j]), hi = fmax(hi, amp[j]);
    printf("  %s, omega_1 = omega_2 = %.0f %% of omega: cycles 10-20 %.4f, "
           "50-400 %.4f .. %.4f of F0 / (k tg)\n", sc_sid_scheme_name(kLaws[l]),
           100 * fractions[f], amp[1], lo, hi);
    ENSURE(lo >= 0.98 && hi <= 1.02);
    ENSURE(hi / lo - 1.0 <= 0.01);
  }
}

// Successive peak ratios of a free decay at f_hz; `rested`: the element
// settled at rest (at 0) and the mass then pulled to kRelease, else the
// zero state with the mass released there.
static int run_decay(scSidScheme law, double f_hz, bool rested, double *ratio,
                     int want) {
  const double w = 2.0 * M_PI * f_hz, k = kMass * w * w;
  const double dt = 1.0 / (kStepsPerCycle * f_hz);
  Slider1 s = slider1_create(kMass);
  scSidParams p = sc_sid_default(k, kLoss, 0.01 * w);
  p.scheme = law;
  scOdeAxisSid e;
  scError err = {{0}};
  if (!sc_ode_axis_sid_init(&e, s.joint, &p, 0.0, &err)) {
    fprintf(stderr, "%s\n", err.message);
    abort();
  }
  if (rested) sc_ode_axis_sid_settle(&e);
  dBodySetPosition(s.body, 0, 0, kRelease);
  scForceRegistry *reg = sc_force_registry_create();
  sc_force_registry_add_axis_sid(reg, "mount", &e);
  PeakFinder pf = {0};
  double last = kRelease;
  int n = 0;
  for (long i = 1; i <= (long)((want + 2) * kStepsPerCycle) && n < want; ++i) {
    sc_force_registry_apply(reg, dt);
    dWorldStep(s.world, dt);
    double pk, tp;
    if (peak_feed(&pf, i * dt, dJointGetSliderPosition(s.joint), dt, &pk, &tp)) {
      ratio[n++] = pk / last;
      last = pk;
    }
  }
  sc_force_registry_destroy(reg);
  slider1_destroy(&s);
  return n;
}

static void test_free_decay_ratio_is_constant(void) {
  const double hz[3] = {5, 20, 80}, isd = exp(-M_PI * kLoss);
  for (int l = 0; l < 2; ++l)
  for (int i = 0; i < 3; ++i) {
    for (int rested = 0; rested < 2; ++rested) {
      double r[15];
      int n = run_decay(kLaws[l], hz[i], rested, r, 15);
      double lo = INFINITY, hi = -INFINITY;
      for (int c = 0; c < n; ++c) lo = fmin(lo, r[c]), hi = fmax(hi, r[c]);
      printf("  %s, %2.0f Hz, %s: first %.4f, all %.4f .. %.4f (exp(-pi tg) "
             "= %.4f)\n", sc_sid_scheme_name(kLaws[l]), hz[i],
             rested ? "rested, pulled" : "zero state", r[0], lo, hi, isd);
      ENSURE(n == 15);
      ENSURE(lo >= 0.95 * r[0] && hi <= 1.05 * r[0]);
      ENSURE(lo >= 0.85 * isd && hi <= 1.0 * isd);
    }
  }
}

// The tracking law has no mean loop to go unstable (docs/sid.md): at
// tg(phi) = 1, where the paper's law would need omega_1 + omega_2 > omega
// / 2, the forced free mass is steady at F0 / (k tg) with omega_1 = 1 %.
static void test_tracking_steady_at_loss_one(void) {
  enum { kWin = 40 };
  double amp[kWin], lo = INFINITY, hi = -INFINITY;
  run_resonance(SC_SID_TRACKING, 1.0, 10.0, 0.01, kWin, amp);
  for (int j = 5; j < kWin; ++j) lo = fmin(lo, amp[j]), hi = fmax(hi, amp[j]);
  printf("  tracking, tg = 1: cycles 50-400 %.4f .. %.4f of F0 / (k tg)\n",
         lo, hi);
  ENSURE(lo >= 0.98 && hi <= 1.02);
  ENSURE(hi / lo - 1.0 <= 0.01);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_resonance_is_steady_at_f0_over_k_tg, filter);
  RUN_TEST(test_free_decay_ratio_is_constant, filter);
  RUN_TEST(test_tracking_steady_at_loss_one, filter);
  dCloseODE();
  TEST_MAIN_END();
}
