// Forced response at resonance of a 1 kg mass on a linear SID mount on ODE
// (acceptance test 3 of docs/ode-elements.md). At the natural frequency the
// complex stiffness k (1 + j tg(phi)) gives the amplitude F0 / (k tg(phi)):
// the mass and the spring cancel and only the loss is left. SID with
// omega_1 = omega_2 = 5% of omega must reach it within 3% in steady state.
//
// Below that the mean of the motion is not steady. A constant part c of y
// (in units of its amplitude X / omega) makes the damping term asymmetric:
// its mean is -k tg X g(c), g'(0) = 1/2, so the free mass takes a mean
// offset x_m = tg X g(c); the moving average follows x_m at omega_2 and
// the lag x_m - zbar feeds y (eq. 18). Linearised, with y_c = c X / omega:
//   dy_c/dt = -omega_1 y_c + u,  du/dt = G dy_c/dt - omega_2 u,
//   G = dx_m/dy_c = tg omega / 2,
// so (s + omega_1)(s + omega_2) = G s: the constant part of y grows when
// omega_1 + omega_2 < tg omega / 2, i.e. omega_1 < tg omega / 4 = 5% of
// omega here (tg = 0.2). At 1-2% the start transient's constant part is
// not forgotten but grows into a slow relaxation oscillation of y's mean
// and of the mean position, and the amplitude wanders: measured and
// printed for the doc.
#include <ode/ode.h>

#include "ode_util.h"
#include "sidcar/ode_sid.h"
#include "test.h"

static const double kMass = 1.0;  // [kg]
static const double kFreq = 10.0; // natural frequency [Hz]
static const double kLoss = 0.2;  // tg(phi)
static const double kForce = 1.0; // F0 [N]
static const double kStepsPerCycle = 2000.0;


typedef struct Window {
  double amplitude; // (max - min) / 2 [m]
  double mean;      // time average of x [m]
  double y_mean;    // time average of y [m s]
} Window;

// Runs `cycles` cycles of the drive at the natural frequency with omega_1
// = omega_2 = `fraction` * omega and returns the amplitude and mean over
// each window of 10 cycles (nwin = cycles / 10).
static int run_forced(double fraction, int cycles, Window *win) {
  const double w = 2.0 * M_PI * kFreq, k = kMass * w * w;
  const double dt = 1.0 / (kStepsPerCycle * kFreq);
  Slider1 s = slider1_create(kMass);
  scSidParams p = sc_sid_default(k, kLoss, fraction * w);
  scOdeAxisSid e;
  scError err = {{0}};
  if (!sc_ode_axis_sid_init(&e, s.joint, &p, 0.0, &err)) {
    fprintf(stderr, "%s\n", err.message);
    abort();
  }
  SineForce drive = {s.body, kForce, w, 0.0};
  scForceRegistry *reg = sc_force_registry_create();
  sc_force_registry_add(reg, "drive", sine_force_apply, &drive, NULL, 0, NULL,
                        NULL);
  sc_force_registry_add_axis_sid(reg, "mount", &e);
  const long per_window = (long)(10 * kStepsPerCycle);
  int nwin = cycles / 10;
  for (int j = 0; j < nwin; ++j) {
    double lo = INFINITY, hi = -INFINITY, sum = 0.0, ysum = 0.0;
    for (long i = 0; i < per_window; ++i) {
      sc_force_registry_apply(reg, dt);
      dWorldStep(s.world, dt);
      double x = dJointGetSliderPosition(s.joint);
      if (x < lo) lo = x;
      if (x > hi) hi = x;
      sum += x;
      ysum += e.state.y;
    }
    win[j].amplitude = 0.5 * (hi - lo);
    win[j].mean = sum / (double)per_window;
    win[j].y_mean = ysum / (double)per_window;
  }
  sc_force_registry_destroy(reg);
  slider1_destroy(&s);
  return nwin;
}

static void test_resonance_amplitude_is_f0_over_k_loss(void) {
  const double w = 2.0 * M_PI * kFreq, k = kMass * w * w;
  const double x_isd = kForce / (k * kLoss);
  enum { kCycles = 400, kWin = kCycles / 10 };
  Window win[kWin];
  const double fractions[] = {0.08, 0.06, 0.05, 0.045, 0.02, 0.01};
  printf("  amplitude / (F0 / (k tg)), mean x / (F0 / (k tg)) and mean y / "
         "(F0 / (k tg omega)) in windows of 10 cycles:\n");
  for (size_t f = 0; f < sizeof fractions / sizeof fractions[0]; ++f) {
    double fr = fractions[f];
    int n = run_forced(fr, kCycles, win);
    ENSURE(n == kWin);
    printf("  omega_1 = omega_2 = %.1f%% of omega:\n   ", 100.0 * fr);
    for (int j = 1; j < n; j += 3)
      printf(" c%d %.3f %+.3f %+.2f%s", 10 * j + 10, win[j].amplitude / x_isd,
             win[j].mean / x_isd, win[j].y_mean * w / x_isd,
             (j - 1) % 12 == 9 ? "\n   " : "");
    double lo = INFINITY, hi = -INFINITY, mmax = 0.0;
    for (int j = 5; j < n; ++j) { // after cycle 50
      double a = win[j].amplitude / x_isd;
      if (a < lo) lo = a;
      if (a > hi) hi = a;
      if (fabs(win[j].mean) / x_isd > mmax) mmax = fabs(win[j].mean) / x_isd;
    }
    printf("\n    after cycle 50: amplitude %.3f to %.3f, max |mean| %.3f\n",
           lo, hi, mmax);
    printf("    cycles 10-20, 40-50, 100-110, 190-200, 290-300, 390-400:");
    const int row[6] = {1, 4, 10, 19, 29, 39};
    for (int j = 0; j < 6; ++j) printf(" %.3f", win[row[j]].amplitude / x_isd);
    printf("\n");
    double last = win[n - 1].amplitude;
    if (fr >= 0.05) {
      // steady: within 3% of the complex stiffness, the mean forgotten
      ENSURE_REL(last, x_isd, 0.03);
      ENSURE(fabs(win[n - 1].mean) < 0.01 * x_isd);
    } else if (fr <= 0.02) {
      // below tg / 4 (with margin): not steady after 400 cycles (~8 / omega_1)
      ENSURE(hi - lo > 0.03);
      ENSURE(mmax > 0.03);
    }
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_resonance_amplitude_is_f0_over_k_loss, filter);
  dCloseODE();
  TEST_MAIN_END();
}
