// Free decay of a 1 kg mass on a linear SID mount on ODE (acceptance test
// 2 of docs/ode-elements.md): rate independence of the first cycle against
// a viscous damper, later cycles, and energy conservation without loss.
//
// One DOF: a body on a slider to the world with an axis SID. A slider has
// exactly one degree of freedom, so nothing but the mount's mode is
// excited; a bushing with five stiff channels would add five stiff modes
// that limit the step and leak energy through their own SID damping.
//
// Set SIDCAR_FREE_DECAY_DATA=path to write the histories and the per-cycle
// ratios for tools/plot_free_decay.sh (the test itself needs no gnuplot).
#include <ode/ode.h>

#include "ode_util.h"
#include "sidcar/ode_sid.h"
#include "test.h"

enum { kMaxPeaks = 64 };

static const double kMass = 1.0;     // [kg]
static const double kLoss = 0.1;     // tg(phi)
static const double kOmega12 = 2.0;  // omega_1 = omega_2 [1/s]
static const double kRelease = 0.01; // initial displacement [m]
static const double kStepsPerCycle = 2000.0;

typedef enum DampKind { DAMP_SID, DAMP_VISCOUS } DampKind;

// How the SID element starts. FRESH: held at x0 and released, element
// state zero at the release (the paper's start, eq. 17). RESTED: the mount
// rested undeflected (state settled at 0), was pulled to x0 and released.
// STRUCK: at rest at 0, state zero, hit to velocity omega x0.
typedef enum Start { START_FRESH, START_RESTED, START_STRUCK } Start;

typedef struct Decay {
  int npeaks;
  double peak[kMaxPeaks];  // positive maxima after the release [m]
  double ratio[kMaxPeaks]; // ratio[n] = peak[n] / (n ? peak[n-1] : release)
} Decay;

// A viscous spring-damper on the slider, through the registry's callback.
typedef struct Viscous {
  dJointID joint;
  double k, c; // [N/m], [N s/m]
  scChannel channel;
} Viscous;

static void viscous_apply(void *element, double dt) {
  (void)dt;
  Viscous *e = element;
  double x = dJointGetSliderPosition(e->joint);
  double v = dJointGetSliderPositionRate(e->joint);
  double f = e->k * x + e->c * v;
  e->channel = (scChannel){x, v, e->k * x, e->c * v, f, 0.0};
  dJointAddSliderForce(e->joint, -f);
}

// Natural frequency f_hz [Hz]: k = m (2 pi f)^2; dt = 1 / (2000 f). The
// viscous damper has c = k_5 tg(phi) / omega_5: the loss tg(phi) at 5 Hz.
static Decay run_decay(double f_hz, DampKind kind, Start start, double loss,
                       int cycles, FILE *data, const char *label) {
  Decay d;
  memset(&d, 0, sizeof d);
  const double w = 2.0 * M_PI * f_hz, k = kMass * w * w;
  const double dt = 1.0 / (kStepsPerCycle * f_hz);
  const double w5 = 2.0 * M_PI * 5.0;
  Slider1 s = slider1_create(kMass);
  if (start == START_FRESH) dBodySetPosition(s.body, 0, 0, kRelease);

  scForceRegistry *reg = sc_force_registry_create();
  scSidParams p = sc_sid_default(k, loss, kOmega12);
  scOdeAxisSid sid;
  Viscous visc;
  memset(&visc, 0, sizeof visc);
  visc.joint = s.joint;
  visc.k = k;
  visc.c = kMass * w5 * loss; // = k_5 tg(phi) / omega_5
  scError err = {{0}};
  if (kind == DAMP_SID) {
    if (!sc_ode_axis_sid_init(&sid, s.joint, &p, 0.0, &err)) {
      fprintf(stderr, "%s\n", err.message);
      abort();
    }
    sc_force_registry_add_axis_sid(reg, "mount", &sid);
    if (start == START_RESTED) {
      sc_ode_axis_sid_settle(&sid); // at 0
      dBodySetPosition(s.body, 0, 0, kRelease);
    }
  } else {
    static const char *const names[1] = {"x"};
    sc_force_registry_add(reg, "viscous", viscous_apply, &visc, &visc.channel,
                          1, names, NULL);
  }
  if (start == START_STRUCK) dBodySetLinearVel(s.body, 0, 0, w * kRelease);
  if (data) fprintf(data, "# %s, %.0f Hz: t f [cycles], x / x0\n", label, f_hz);
  PeakFinder pf = {0};
  long steps = (long)((cycles + 1) * kStepsPerCycle);
  if (data) fprintf(data, "0 %d\n", start == START_STRUCK ? 0 : 1);
  for (long i = 1; i <= steps && d.npeaks < kMaxPeaks; ++i) {
    sc_force_registry_apply(reg, dt);
    dWorldStep(s.world, dt);
    double x = dJointGetSliderPosition(s.joint), pk, tp;
    if (peak_feed(&pf, i * dt, x, dt, &pk, &tp)) {
      d.ratio[d.npeaks] = pk / (d.npeaks ? d.peak[d.npeaks - 1] : kRelease);
      d.peak[d.npeaks++] = pk;
    }
    if (data && i % 20 == 0)
      fprintf(data, "%.6f %.6e\n", i * dt * f_hz, x / kRelease);
  }
  if (data) fprintf(data, "\n\n");
  sc_force_registry_destroy(reg);
  slider1_destroy(&s);
  return d;
}

static FILE *data_file(void) {
  const char *path = getenv("SIDCAR_FREE_DECAY_DATA");
  if (!path || !*path) return NULL;
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "cannot write %s\n", path);
  return f;
}

static void print_ratios(const char *what, double f_hz, const Decay *d,
                         int cycles) {
  printf("  %-22s %2.0f Hz:", what, f_hz);
  for (int n = 0; n < d->npeaks && n < cycles; ++n)
    printf(" %.3f", d->ratio[n]);
  printf("\n");
}

// The per-cycle ratios of the three cases as one gnuplot table ("?" where
// a case has stopped oscillating).
static void write_ratio_table(FILE *data, Decay d[3][3], int cycles,
                              double isd) {
  fprintf(data, "# cycle, amplitude ratio: SID released 5 20 80 Hz, SID "
                "rested 5 20 80 Hz, viscous 5 20 80 Hz, complex stiffness\n");
  for (int n = 0; n < cycles; ++n) {
    fprintf(data, "%d", n + 1);
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) {
        if (n < d[c][i].npeaks)
          fprintf(data, " %.5f", d[c][i].ratio[n]);
        else
          fprintf(data, " ?");
      }
    fprintf(data, " %.5f\n", isd);
  }
}

// Acceptance test 2. A mass held at x0 and released, the element starting
// at the release (state zero, the paper's eq. 17):
// - the first cycle's amplitude ratio does not depend on the frequency (5,
//   20, 80 Hz within 4%) and lies between 0.85 and 1.0 times the complex
//   stiffness value exp(-pi tg(phi)) = 0.730;
// - a viscous damper tuned to the same loss at 5 Hz (c = k_5 tg / omega_5)
//   gives exp(-2 pi zeta / sqrt(1 - zeta^2)), zeta = tg omega_5 / (2
//   omega): 0.73, 0.92, 0.98;
// - later cycles decay faster than the complex stiffness predicts: the
//   moving average starts at x0 and forgets it only at omega_2, so x - zbar
//   has a mean and y a constant part, which keeps growing at 80 Hz.
// Also, the same mount that rested undeflected (state settled at 0) before
// it was pulled to x0 follows the complex stiffness in the first cycle
// (within 1%: the release leaves y a constant part of zeta = 5% of its
// amplitude, and omega_1/omega <= 6.4% bends y's phase, both second order).
static void test_free_decay_rate_independence(void) {
  const double hz[3] = {5.0, 20.0, 80.0};
  const double isd = exp(-M_PI * kLoss);
  const int cycles = 10;
  FILE *data = data_file();
  Decay d[3][3]; // [released, rested, viscous][frequency]
  const char *label[3] = {"SID released", "SID rested", "viscous at 5 Hz"};
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i)
      d[c][i] = run_decay(hz[i], c == 2 ? DAMP_VISCOUS : DAMP_SID,
                          c == 1 ? START_RESTED : START_FRESH, kLoss, cycles,
                          data, label[c]);
  if (data) {
    write_ratio_table(data, d, cycles, isd);
    fclose(data);
  }
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i) print_ratios(label[c], hz[i], &d[c][i], cycles);
  // for the doc only: struck from rest (the first "ratio" is the first
  // peak over omega x0 / omega, not a cycle)
  for (int i = 0; i < 3; ++i) {
    Decay st =
        run_decay(hz[i], DAMP_SID, START_STRUCK, kLoss, cycles, NULL, "");
    print_ratios("SID struck", hz[i], &st, cycles);
  }
  printf("  complex stiffness exp(-pi tg) = %.4f\n", isd);

  const Decay *sid = d[0], *rest = d[1], *visc = d[2];
  double lo = sid[0].ratio[0], hi = lo;
  for (int i = 0; i < 3; ++i) {
    ENSURE(sid[i].npeaks >= 4 && rest[i].npeaks >= 4);
    ENSURE(visc[i].npeaks >= cycles);
    double r = sid[i].ratio[0];
    if (r < lo) lo = r;
    if (r > hi) hi = r;
    ENSURE(r >= 0.85 * isd && r <= 1.0 * isd);
    // viscous: ratio per damped period; the symplectic-Euler step changes
    // the exponent by zeta omega dt (< 2e-4 here)
    double zeta = kLoss * 5.0 / (2.0 * hz[i]);
    double expect = exp(-2.0 * M_PI * zeta / sqrt(1.0 - zeta * zeta));
    for (int n = 0; n < cycles; ++n) ENSURE_REL(visc[i].ratio[n], expect, 2e-3);
    // later cycles: more damping than the complex stiffness
    for (int n = 1; n < 4; ++n) ENSURE(sid[i].ratio[n] < isd);
    // rested before the pull: the complex stiffness's first cycle
    ENSURE_REL(rest[i].ratio[0], isd, 0.01);
  }
  ENSURE(hi / lo - 1.0 <= 0.04);
  // at 80 Hz each cycle loses more than the one before
  ENSURE(sid[2].ratio[3] < sid[2].ratio[2] &&
         sid[2].ratio[2] < sid[2].ratio[1]);
}

// Without loss the mount is a linear spring and ODE's step is symplectic
// Euler for it (v += dt F(x) / m, then x += dt v). That map does not keep
// E = m v^2/2 + k x^2/2 (it oscillates by ~omega dt / 2 relative within
// each cycle) but keeps exactly the modified energy
//   E_h = m v^2/2 + k x^2/2 - dt k x v / 2
// with (x, v) the position and velocity after the same step. So E_h must
// stay constant to round-off over 100 cycles (required: 1e-6 relative).
static void test_lossless_energy_is_conserved(void) {
  const double f_hz = 20.0, w = 2.0 * M_PI * f_hz, k = kMass * w * w;
  const double dt = 1.0 / (kStepsPerCycle * f_hz);
  Slider1 s = slider1_create(kMass);
  dBodySetPosition(s.body, 0, 0, kRelease);
  scSidParams p = sc_sid_default(k, 0.0, kOmega12);
  scOdeAxisSid e;
  scError err = {{0}};
  ENSURE(sc_ode_axis_sid_init(&e, s.joint, &p, 0.0, &err));
  double x = kRelease, v = 0.0;
  const double e0 = 0.5 * k * x * x;
  double max_mod = 0.0, max_plain = 0.0;
  for (long i = 0; i < (long)(100 * kStepsPerCycle); ++i) {
    sc_ode_axis_sid_apply(&e, dt);
    dWorldStep(s.world, dt);
    x = dJointGetSliderPosition(s.joint);
    v = dJointGetSliderPositionRate(s.joint);
    double plain = 0.5 * kMass * v * v + 0.5 * k * x * x;
    double mod = plain - 0.5 * dt * k * x * v;
    if (fabs(mod / e0 - 1.0) > max_mod) max_mod = fabs(mod / e0 - 1.0);
    if (fabs(plain / e0 - 1.0) > max_plain) max_plain = fabs(plain / e0 - 1.0);
  }
  printf("  100 cycles at 20 Hz: max |E_h/E0 - 1| = %.2e, max |E/E0 - 1| = "
         "%.2e (omega dt / 2 = %.2e)\n",
         max_mod, max_plain, w * dt / 2.0);
  ENSURE(max_mod < 1e-6);
  slider1_destroy(&s);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_free_decay_rate_independence, filter);
  RUN_TEST(test_lossless_energy_is_conserved, filter);
  dCloseODE();
  TEST_MAIN_END();
}
