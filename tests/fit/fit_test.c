// sidcar fit (include/sidcar/fit.h): round trips from data made with known
// parameters and 1 % noise, the appendix's loops as measured data, and
// viscous data that SID cannot describe (issue 18, part 2).
//
// The data are made independently of the fit's own simulation: sine tests
// are driven from rest (sc_rig_drive, the appendix's way) for 8 / omega_1
// so the start transient has decayed to e^-8, then analysed over their
// last cycles; the fit instead starts each test on its steady cycle
// (sc_rig_steady). Histories are the rig's forces plus noise.
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "sidcar/fit.h"
#include "sidcar/rig.h"
#include "sidcar/table_file.h"
#include "test.h"

// Deterministic normal deviates (xorshift64*, Box-Muller).
static uint64_t rng_state = 0x2545F4914F6CDD1DULL;
static double uniform(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return ((rng_state * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}
static double normal(void) {
  double u1 = uniform(), u2 = uniform();
  return sqrt(-2.0 * log(u1 > 0 ? u1 : 1e-300)) * cos(2.0 * M_PI * u2);
}

static const double kNoise = 0.01; // 1 % relative noise on every datum

// A sine test of element p from rest, measured on its last quarter of
// cycles after 8 / omega_1 (at least 20 cycles), 256 samples a cycle.
static bool measure(const scSidParams *p, double f_hz, double amp,
                    double preload, scFitPoint *out) {
  double settle = fmax(8.0 / fmax(p->omega1, 1e-9), 20.0 / f_hz); // [s]
  scRigSine g = {f_hz, amp, 0.0, 2.0 / f_hz, settle + 8.0 / f_hz,
                 256.0 * f_hz};
  size_t n = sc_rig_sine_count(&g);
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
  double *v = malloc(n * sizeof *v), *f = malloc(n * sizeof *f);
  sc_rig_sine_fill(&g, t, x);
  for (size_t i = 0; i < n; ++i) x[i] += preload;
  scError err = {{0}};
  scRigSummary s;
  // The preload is applied from the start: the element rests there first.
  bool ok = sc_rig_drive(p, t, x, n, v, f, NULL, &err) &&
            sc_rig_analyze(p, t, x, f, n, settle, f_hz, &s, &err);
  if (!ok) fprintf(stderr, "measure: %s\n", err.message);
  free(t);
  free(x);
  free(v);
  free(f);
  *out = (scFitPoint){f_hz, amp, preload, s.dynamic_stiffness,
                      s.loss_angle_deg, 0};
  return ok;
}

// 1 % noise on |K*| and on tg(phi), multiplicative.
static void add_noise(scFitPoint *q) {
  q->stiffness *= exp(kNoise * normal());
  double tg = tan(q->loss_deg * M_PI / 180.0) * exp(kNoise * normal());
  q->loss_deg = atan(tg) * 180.0 / M_PI;
}

// The largest difference of the two backbones over [lo, hi] over the
// largest force there [-].
static double backbone_error(const scCurve *a, const scCurve *b, double lo,
                             double hi) {
  double worst = 0, peak = 0;
  for (int i = 0; i <= 400; ++i) {
    double x = lo + (hi - lo) * i / 400.0;
    worst = fmax(worst, fabs(sc_curve_force(a, x) - sc_curve_force(b, x)));
    peak = fmax(peak, fabs(sc_curve_force(b, x)));
  }
  return worst / peak;
}

static void print_params(const scFitResult *r) {
  for (int i = 0; i < r->nparam; ++i)
    printf("  %-12s %-12.6g [%.6g, %.6g] %d\n", r->param[i].name,
           r->param[i].value, r->param[i].ci_lo, r->param[i].ci_hi,
           r->param[i].identifiability);
  printf("  rms %.4g, %d evaluations, converged %d\n", r->rms,
         r->evaluations, r->converged);
}

// Fits pb with its default parameters: true when the fit ran and
// converged (r then holds it: sc_fit_result_free), the parameters printed.
static bool fit(const scFitProblem *pb, scFitResult *r) {
  scFitParam params[SC_FIT_MAX_PARAMS];
  int np = sc_fit_parameters(pb, params);
  scError err = {{0}};
  if (!sc_fit_run(pb, params, np, r, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  print_params(r);
  if (!r->converged) sc_fit_result_free(pb, r);
  return r->converged;
}

// The reported 95 % intervals of omega_1 are checked over every noise
// realisation of the round trips together (test_interval_coverage): one
// interval misses the truth 1 time in 20 by design, so a single one is no
// test, but 3 misses in 8 would happen 6 times in 1000 with right
// intervals.
static int intervals = 0, covered = 0;

static void count_interval(const scFitResult *r, const char *name,
                           double truth) {
  int i = sc_fit_param_index(r->param, r->nparam, name);
  bool in = i >= 0 && truth >= r->param[i].ci_lo && truth <= r->param[i].ci_hi;
  ++intervals;
  covered += in;
  if (!in) printf("  the interval of %s misses %g\n", name, truth);
}

static double value(const scFitResult *r, const char *name) {
  int i = sc_fit_param_index(r->param, r->nparam, name);
  return i >= 0 ? r->param[i].value : NAN;
}

// The rms of a fit to SID data with 1 % noise, for the viscous test.
static double sid_rms = NAN;

// Linear backbone from sine tests at 0.5..50 Hz and two amplitudes, three
// noise realisations: k and tg within 2 % each time; omega_1 = omega_2 =
// 2 pi 0.05 1/s (10 % of the lowest test frequency, where they still show)
// counted for the intervals' coverage.
static void test_round_trip_linear(void) {
  scSidParams truth = sc_sid_default(2e5, 0.25, 2.0 * M_PI * 0.05);
  sc_sid_fill_defaults(&truth);
  static const double freqs[] = {0.5, 1, 2, 5, 10, 20, 50};
  static const double amps[] = {1e-3, 3e-3};
  scFitPoint clean[14];
  size_t n = 0;
  for (size_t a = 0; a < 2; ++a)
    for (size_t k = 0; k < 7; ++k)
      ENSURE(measure(&truth, freqs[k], amps[a], 0.0, &clean[n++]));
  for (int realisation = 0; realisation < 3; ++realisation) {
    scFitPoint pts[14];
    for (size_t i = 0; i < n; ++i) {
      pts[i] = clean[i];
      add_noise(&pts[i]);
    }
    scFitProblem pb = {.backbone = SC_FIT_LINEAR, .scheme = SC_SID_EXACT,
                       .stiffness = SC_SID_SECANT, .points = pts,
                       .npoints = n, .samples_per_cycle = 256};
    scFitResult r;
    ENSURE(fit(&pb, &r));
    ENSURE_REL(value(&r, "k"), 2e5, 0.02);
    ENSURE_REL(value(&r, "loss"), 0.25, 0.02);
    count_interval(&r, "omega1", truth.omega1);
    // 1 % noise on each of 2 n residuals leaves an rms of about 1 %.
    ENSURE(r.rms > 0.5 * kNoise && r.rms < 1.5 * kNoise);
    ENSURE(!r.misfit);
    sid_rms = r.rms;
    sc_fit_result_free(&pb, &r);
  }
}

// Linear + compression stop from sine tests at three frequencies, four
// amplitudes and two preloads, two noise realisations: the backbone within
// 2 % over the data's deflections, tg within 2 %.
static void test_round_trip_stop(void) {
  scSidParams truth = sc_sid_default(1e5, 0.2, 2.0 * M_PI * 0.1);
  sc_sid_fill_defaults(&truth);
  truth.curve.compression = (scStop){true, 2e-3, 2e8, 2.0};
  static const double freqs[] = {1, 5, 20};
  static const double amps[] = {1e-3, 2e-3, 3e-3, 4e-3};
  static const double preloads[] = {0.0, 1.5e-3};
  scFitPoint clean[24];
  size_t n = 0;
  for (size_t p = 0; p < 2; ++p)
    for (size_t a = 0; a < 4; ++a)
      for (size_t k = 0; k < 3; ++k)
        ENSURE(measure(&truth, freqs[k], amps[a], preloads[p], &clean[n++]));
  for (int realisation = 0; realisation < 2; ++realisation) {
    scFitPoint pts[24];
    for (size_t i = 0; i < n; ++i) {
      pts[i] = clean[i];
      add_noise(&pts[i]);
    }
    scFitProblem pb = {.backbone = SC_FIT_STOP, .scheme = SC_SID_EXACT,
                       .stiffness = SC_SID_SECANT, .points = pts,
                       .npoints = n, .samples_per_cycle = 256};
    scFitResult r;
    ENSURE(fit(&pb, &r));
    double e = backbone_error(&r.params.curve, &truth.curve, -4e-3, 5.5e-3);
    printf("  backbone error %.4g\n", e);
    ENSURE(e < 0.02);
    ENSURE_REL(value(&r, "loss"), 0.2, 0.02);
    count_interval(&r, "omega1", truth.omega1);
    sc_fit_result_free(&pb, &r);
  }
}

// A tabulated backbone from three force histories (ramped sines at 2, 8
// and 30 Hz, 2, 4 and 6 mm), three realisations of 1 % noise (of the
// force's RMS) on every force sample: the table fitted at the true nodes
// within 2 % of the peak force, tg within 2 %.
static void test_round_trip_table(void) {
  static const double xs[] = {-6e-3, -4e-3, -2e-3, 0, 2e-3, 4e-3, 6e-3};
  static const double fs[] = {-700, -420, -190, 0, 210, 520, 1100};
  scSidParams truth = sc_sid_default(0.0, 0.15, 2.0 * M_PI * 0.2);
  sc_sid_fill_defaults(&truth);
  scError err = {{0}};
  ENSURE(sc_curve_table(&truth.curve, xs, fs, 7, &err));
  static const double freqs[] = {2, 8, 30}, amps[] = {2e-3, 4e-3, 6e-3};
  double *t[3], *x[3], *clean[3], *f[3], *v[3], rms[3];
  size_t n[3];
  for (int k = 0; k < 3; ++k) {
    scRigSine g = {freqs[k], amps[k], 0.0, 2.0 / freqs[k], 6.0 / freqs[k],
                   256.0 * freqs[k]};
    n[k] = sc_rig_sine_count(&g);
    t[k] = malloc(n[k] * sizeof(double));
    x[k] = malloc(n[k] * sizeof(double));
    clean[k] = malloc(n[k] * sizeof(double));
    f[k] = malloc(n[k] * sizeof(double));
    v[k] = malloc(n[k] * sizeof(double));
    sc_rig_sine_fill(&g, t[k], x[k]);
    sc_rig_drive(&truth, t[k], x[k], n[k], v[k], clean[k], NULL, &err);
    clean[k][n[k] - 1] = clean[k][n[k] - 2]; // the rig gives n - 1 forces
    rms[k] = 0;
    for (size_t i = 0; i + 1 < n[k]; ++i)
      rms[k] += clean[k][i] * clean[k][i] / (double)(n[k] - 1);
    rms[k] = sqrt(rms[k]);
  }
  bool all = true;
  for (int realisation = 0; all && realisation < 3; ++realisation) {
    scFitHistory h[3];
    for (int k = 0; k < 3; ++k) {
      for (size_t i = 0; i < n[k]; ++i)
        f[k][i] = clean[k][i] + kNoise * rms[k] * normal();
      h[k] = (scFitHistory){"history", n[k], t[k], x[k], f[k], 0.0};
    }
    scFitProblem pb = {.backbone = SC_FIT_TABLE, .scheme = SC_SID_EXACT,
                       .stiffness = SC_SID_SECANT, .histories = h,
                       .nhistories = 3, .ntable = 7};
    for (int i = 0; i < 7; ++i) pb.table_x[i] = xs[i];
    scFitResult r;
    all = fit(&pb, &r);
    if (!all) break;
    double e = backbone_error(&r.params.curve, &truth.curve, -6e-3, 6e-3);
    printf("  backbone error %.4g\n", e);
    all = all && e < 0.02 && fabs(value(&r, "loss") / 0.15 - 1) < 0.02;
    count_interval(&r, "omega1", truth.omega1);
    sc_fit_result_free(&pb, &r);
  }
  for (int k = 0; k < 3; ++k)
    free(t[k]), free(x[k]), free(clean[k]), free(f[k]), free(v[k]);
  sc_curve_release(&truth.curve);
  ENSURE(all);
}

// The appendix's three loops (the paper's Scilab script's output) fitted
// as measured data: its stiffness, stop and tg(phi) within 1 %.
static void test_appendix_loops(void) {
  static const char *const files[] = {"ref_20hz.txt", "ref_40hz.txt",
                                      "ref_60hz.txt"};
  scTable tab[3];
  double *col[3][3];
  scFitHistory h[3];
  scError err = {{0}};
  for (int k = 0; k < 3; ++k) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", SIDCAR_REFERENCE_DIR, files[k]);
    static const char *const names[] = {"t", "x", "f"};
    ENSURE(sc_table_read(path, 3, names, true, 3, &tab[k], &err));
    for (int c = 0; c < 3; ++c) {
      col[k][c] = malloc(tab[k].rows * sizeof(double));
      sc_table_column(&tab[k], (size_t)c, col[k][c]);
    }
    h[k] = (scFitHistory){files[k], tab[k].rows, col[k][0], col[k][1],
                          col[k][2], 0.0};
  }
  // The script has omega_1 = 0.2 and omega_2 = 1e-4: both free.
  scFitProblem pb = {.backbone = SC_FIT_STOP, .scheme = SC_SID_EXACT,
                     .stiffness = SC_SID_SECANT, .omega2_free = true,
                     .histories = h, .nhistories = 3};
  scFitResult r;
  bool ok = fit(&pb, &r);
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) free(col[k][c]);
    sc_table_free(&tab[k]);
  }
  ENSURE(ok);
  // The script's k1 = (2 pi 2)^2 400, stop 2 (x - 0.03)^2 1e6, csi1 0.4.
  ENSURE_REL(value(&r, "k"), pow(2.0 * M_PI * 2.0, 2) * 400.0, 0.01);
  ENSURE_REL(value(&r, "loss"), 0.4, 0.01);
  ENSURE_REL(value(&r, "stop-gap"), 0.03, 0.01);
  ENSURE_REL(value(&r, "stop-coef"), 2e6, 0.01);
  ENSURE_REL(value(&r, "stop-exp"), 2.0, 0.01);
  sc_fit_result_free(&pb, &r);
}

// Viscous data: a spring-damper's loss angle rises tenfold over a decade
// (tg = c w / k from 0.05 at 1 Hz to 0.5 at 10 Hz), |K*| = k sqrt(1 +
// tg^2), 1 % noise. SID, rate-independent, cannot follow: its residual is
// at least 10x that of SID data with the same noise, and it says so.
static void test_viscous_misfit(void) {
  ENSURE(!isnan(sid_rms)); // test_round_trip_linear ran first
  scFitPoint pts[14];
  size_t n = 0;
  for (int a = 0; a < 2; ++a)
    for (int k = 0; k < 7; ++k) {
      double f_hz = pow(10.0, k / 6.0); // 1..10 Hz
      double tg = 0.05 * f_hz;
      pts[n] = (scFitPoint){f_hz, a ? 3e-3 : 1e-3, 0.0,
                            2e5 * sqrt(1 + tg * tg),
                            atan(tg) * 180.0 / M_PI, 0};
      add_noise(&pts[n++]);
    }
  scFitProblem pb = {.backbone = SC_FIT_LINEAR, .scheme = SC_SID_EXACT,
                     .stiffness = SC_SID_SECANT, .points = pts, .npoints = n};
  scFitResult r;
  ENSURE(fit(&pb, &r));
  printf("  rms %.4g against SID data's %.4g: %.1fx; loss slope %.3f\n",
         r.rms, sid_rms, r.rms / sid_rms, r.loss_slope);
  ENSURE(r.rms >= 10.0 * sid_rms);
  ENSURE(r.misfit);
  ENSURE(r.loss_slope > 0.9 && r.loss_slope < 1.1);
  sc_fit_result_free(&pb, &r);
}

// Of the round trips' intervals of omega_1 (3 + 2 + 3), at most 2 miss the
// truth: 3 or more misses of 8 happen 6 times in 1000 when the intervals
// are right (binomial, p = 0.05), and every time when they are 2 times
// too narrow (the linearised ones of the sqrt's cusp, see fit.c).
static void test_interval_coverage(void) {
  printf("  %d of %d intervals hold the truth\n", covered, intervals);
  ENSURE(intervals == 8);
  ENSURE(covered >= intervals - 2);
}

// Bad problems are refused with a message naming what.
static void test_bad_problems(void) {
  scFitPoint bad = {10, 1e-3, 0, 1e5, 95, 7};
  scFitProblem pb = {.backbone = SC_FIT_LINEAR, .scheme = SC_SID_EXACT,
                     .points = &bad, .npoints = 1};
  scFitParam params[SC_FIT_MAX_PARAMS];
  int np = sc_fit_parameters(&pb, params);
  scFitResult r;
  scError err = {{0}};
  ENSURE(!sc_fit_run(&pb, params, np, &r, &err));
  ENSURE(strstr(err.message, "line 7") && strstr(err.message, "loss angle"));
  bad.loss_deg = 10;
  // One sine test (2 data) cannot fix 4 free parameters.
  ENSURE(!sc_fit_run(&pb, params, np, &r, &err));
  ENSURE(strstr(err.message, "free parameters"));
  pb.scheme = SC_SID_LADDER;
  ENSURE(!sc_fit_run(&pb, params, np, &r, &err));
  ENSURE(strstr(err.message, "ladder"));
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_round_trip_linear, filter);
  RUN_TEST(test_round_trip_stop, filter);
  RUN_TEST(test_round_trip_table, filter);
  RUN_TEST(test_appendix_loops, filter);
  RUN_TEST(test_viscous_misfit, filter);
  RUN_TEST(test_interval_coverage, filter);
  RUN_TEST(test_bad_problems, filter);
  TEST_MAIN_END();
}
