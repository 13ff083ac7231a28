// The SID law against the paper: frequency independence, the linear
// element's loop energy, preload and the moving average, tables, and the
// properties the step must keep (sign(0) = 0, secant limit, stability).
#include <string.h>

#include "sidcar/rig.h"
#include "sidcar/sid.h"
#include "test.h"

// The appendix's element: k1 = (2 pi 2)^2 400, stop 2e6 (x - 0.03)^2.
static scSidParams appendix_params(scSidScheme scheme) {
  double ll = 2.0 * M_PI;
  scSidParams p = sc_sid_default((ll * 2.0) * (ll * 2.0) * 400.0, 0.4, 0.2);
  p.omega2 = 1e-4;
  p.curve.compression = (scStop){true, 0.03, 2e6, 2.0};
  p.scheme = scheme;
  return p;
}

typedef struct Run {
  size_t n;
  double *t, *x, *v, *f, *y;
} Run;

static Run run_rig(const scSidParams *p, const scRigSine *g) {
  Run r;
  r.n = sc_rig_sine_count(g);
  r.t = malloc(r.n * sizeof(double));
  r.x = malloc(r.n * sizeof(double));
  r.v = malloc(r.n * sizeof(double));
  r.f = malloc(r.n * sizeof(double));
  r.y = malloc(r.n * sizeof(double));
  sc_rig_sine_fill(g, r.t, r.x);
  scError err = {{0}};
  if (!sc_rig_drive(p, r.t, r.x, r.n, r.v, r.f, r.y, &err)) {
    fprintf(stderr, "rig: %s\n", err.message);
    abort();
  }
  return r;
}

static void free_run(Run *r) {
  free(r->t);
  free(r->x);
  free(r->v);
  free(r->f);
  free(r->y);
}

static scRigSummary analyze(const scSidParams *p, const Run *r, double from,
                            double hz) {
  scRigSummary s;
  scError err = {{0}};
  if (!sc_rig_analyze(p, r->t, r->x, r->f, r->n, from, hz, &s, &err)) {
    fprintf(stderr, "analyze: %s\n", err.message);
    abort();
  }
  return s;
}

// Section 3 of the paper: the nonlinear loop does not change with
// frequency; a viscous damper tuned to the same loss at 20 Hz dissipates
// in proportion to f.
static void test_frequency_independence_of_nonlinear_loop(void) {
  for (int scheme = 0; scheme < 2; ++scheme) {
    scSidParams p = appendix_params((scSidScheme)scheme);
    const double hz[3] = {20.0, 40.0, 60.0};
    double sid[3], visc[3], c_visc = 0.0;
    for (int i = 0; i < 3; ++i) {
      scRigSine g = {hz[i], 0.1, 0.0, 0.5, 1.0, 4096.0};
      Run r = run_rig(&p, &g);
      sid[i] = analyze(&p, &r, 0.5, hz[i]).loop_energy;
      // f = spl(x) + c v, c chosen so that it matches SID at 20 Hz:
      // E = pi c omega X^2.
      if (i == 0) c_visc = sid[0] / (M_PI * 2.0 * M_PI * 20.0 * 0.1 * 0.1);
      for (size_t k = 0; k + 1 < r.n; ++k)
        r.f[k] = sc_curve_force(&p.curve, r.x[k]) + c_visc * r.v[k];
      visc[i] = analyze(&p, &r, 0.5, hz[i]).loop_energy;
      free_run(&r);
    }
    printf("  %s scheme: SID loop energy %.1f %.1f %.1f J, viscous %.1f "
           "%.1f %.1f J\n", scheme ? "paper" : "exact", sid[0], sid[1],
           sid[2], visc[0], visc[1], visc[2]);
    ENSURE_REL(sid[1], sid[0], 0.005);
    ENSURE_REL(sid[2], sid[0], 0.005);
    ENSURE_REL(visc[0], sid[0], 0.01); // tuning check
    ENSURE_REL(visc[1] / visc[0], 2.0, 0.01);
    ENSURE_REL(visc[2] / visc[0], 3.0, 0.01);
  }
}

// A linear element with omega_1 = omega_2 = 1% of omega dissipates
// pi k tg(phi) X^2 per cycle with loss angle atan(tg phi), at any f.
static void test_linear_loop_energy_and_loss_angle(void) {
  const double k = 2e5, loss = 0.25, amp = 0.002;
  const double hz[4] = {1.0, 10.0, 100.0, 1000.0};
  for (int scheme = 0; scheme < 2; ++scheme) {
    for (int i = 0; i < 4; ++i) {
      double w = 2.0 * M_PI * hz[i];
      scSidParams p = sc_sid_default(k, loss, 0.01 * w);
      p.scheme = (scSidScheme)scheme;
      // 20 cycles of ramp, then 100 (about 6 / omega_1) to settle.
      scRigSine g = {hz[i], amp, 0.0, 20.0 / hz[i], 140.0 / hz[i],
                     256.0 * hz[i]};
      Run r = run_rig(&p, &g);
      scRigSummary s = analyze(&p, &r, 120.0 / hz[i], hz[i]);
      double expect = M_PI * k * loss * amp * amp;
      ENSURE_REL(s.loop_energy, expect, 0.01);
      ENSURE_NEAR(s.loss_angle_deg, atan(loss) * 180.0 / M_PI, 0.5);
      ENSURE_REL(s.isd_loop_energy, expect, 1e-6);
      free_run(&r);
    }
  }
}

// Eq. (18)'s reason: a preload (offset 10 X). With the moving average y
// stays of order X/omega and the loop is the unpreloaded one; without it y
// settles at offset/omega_1 and the damping is far too large.
static void test_preload_needs_moving_average(void) {
  const double k = 1e5, loss = 0.2, amp = 0.001, hz = 5.0;
  const double w = 2.0 * M_PI * hz, w1 = 0.01 * w;
  scSidParams p = sc_sid_default(k, loss, w1);
  scRigSine plain = {hz, amp, 0.0, 0.0, 200.0, 128.0 * hz};
  scRigSine loaded = plain;
  loaded.offset = 10.0 * amp;
  double from = 190.0;

  Run r0 = run_rig(&p, &plain);
  double e_plain = analyze(&p, &r0, from, hz).loop_energy;
  free_run(&r0);

  Run r1 = run_rig(&p, &loaded);
  double e_ma = analyze(&p, &r1, from, hz).loop_energy;
  double ymax = 0.0;
  for (size_t i = 0; i + 1 < r1.n; ++i)
    if (r1.t[i] >= from && fabs(r1.y[i]) > ymax) ymax = fabs(r1.y[i]);
  free_run(&r1);

  scSidParams q = p;
  q.omega2 = 0.0; // no moving average
  Run r2 = run_rig(&q, &loaded);
  double e_no = analyze(&q, &r2, from, hz).loop_energy;
  double ymean = 0.0;
  size_t cnt = 0;
  for (size_t i = 0; i + 1 < r2.n; ++i)
    if (r2.t[i] >= from) ymean += r2.y[i], ++cnt;
  ymean /= (double)cnt;
  free_run(&r2);

  // Without the average y = Y0 = offset/omega_1 and the damping force is
  // k tg sign(v) sqrt(Y0 |v|): per cycle 2 pi k tg sqrt(Y0) (X w)^1.5
  // mean|cos|^1.5 / w, against pi k tg X^2.
  double y0 = loaded.offset / w1;
  double mean_cos15 = tgamma(1.25) / (sqrt(M_PI) * tgamma(1.75));
  double predicted = 2.0 * mean_cos15 * sqrt(y0 * w / amp);
  printf("  with moving average: max|y| %.3g (X/omega %.3g), energy %.5g J "
         "(unloaded %.5g J)\n  without: mean y %.4g (offset/omega1 %.4g), "
         "energy ratio %.2f (predicted %.2f)\n", ymax, amp / w, e_ma,
         e_plain, ymean, y0, e_no / e_plain, predicted);
  ENSURE(ymax < 2.0 * amp / w);
  ENSURE_REL(e_ma, e_plain, 0.01);
  ENSURE_REL(ymean, y0, 0.01);
  ENSURE_REL(e_no / e_plain, predicted, 0.02);
  ENSURE(e_no / e_plain > 20.0);
}

// A progressive-stop backbone sampled as a table gives the analytic loop.
static void test_table_reproduces_stop_loop_energy(void) {
  scSidParams p = appendix_params(SC_SID_EXACT);
  enum { N = 49 };
  double xs[N], fs[N];
  for (int i = 0; i < N; ++i) {
    xs[i] = -0.12 + 0.24 * i / (N - 1); // knots at 0 and at the gap 0.03
    fs[i] = sc_curve_force(&p.curve, xs[i]);
  }
  scSidParams q = p;
  scError err = {{0}};
  ENSURE(sc_curve_table(&q.curve, xs, fs, N, &err));
  scRigSine g = {20.0, 0.1, 0.0, 0.5, 1.0, 4096.0};
  Run ra = run_rig(&p, &g), rt = run_rig(&q, &g);
  double ea = analyze(&p, &ra, 0.5, 20.0).loop_energy;
  double et = analyze(&q, &rt, 0.5, 20.0).loop_energy;
  printf("  analytic stop %.2f J, table of %d points %.2f J\n", ea, N, et);
  ENSURE_REL(et, ea, 0.01);
  free_run(&ra);
  free_run(&rt);
  sc_curve_release(&q.curve);
}

static void test_sign_zero_and_secant_limit(void) {
  scSidParams p = appendix_params(SC_SID_EXACT);
  scSidState s = sc_sid_state_zero();
  for (int i = 0; i < 10; ++i) sc_sid_step(&p, &s, 0.01 * i, 1.0, 1e-3);
  ENSURE(s.y != 0.0);
  scSidForce f = sc_sid_step(&p, &s, 0.05, 0.0, 1e-3);
  ENSURE(f.damping == 0.0); // sign(0) = 0
  double k = p.curve.k;
  ENSURE_NEAR(sc_sid_damping_stiffness(&p, 0.0), k, 1e-9 * k);
  ENSURE_NEAR(sc_sid_damping_stiffness(&p, 1e-14), k, 1e-9 * k);
  ENSURE_NEAR(sc_sid_damping_stiffness(&p, -1e-6), k, 1e-6 * k);
  double x = 0.05, fx = sc_curve_force(&p.curve, x);
  ENSURE_NEAR(sc_sid_damping_stiffness(&p, x), fx / x, 1e-9 * fx / x);
  p.stiffness = SC_SID_TANGENT;
  ENSURE_NEAR(sc_sid_damping_stiffness(&p, x), k + 2.0 * 2e6 * 0.02, 1e-6);
  p.stiffness = SC_SID_FIXED;
  p.fixed_ks = 1234.0;
  ENSURE(sc_sid_damping_stiffness(&p, x) == 1234.0);
}

// The exact scheme is stable for any omega dt; the paper's Euler is not
// for omega dt > 2. Both agree at the appendix's small omega dt.
static void test_schemes_stability_and_agreement(void) {
  scSidParams p = sc_sid_default(1e4, 0.2, 1000.0);
  const double dt = 0.01; // omega dt = 10
  scSidState se = sc_sid_state_zero(), sp = sc_sid_state_zero();
  scSidParams pp = p;
  pp.scheme = SC_SID_PAPER;
  double ymax = 0.0;
  for (int i = 0; i < 200; ++i) {
    double x = 0.01 * sin(0.3 * i), v = 0.01 * 0.3 / dt * cos(0.3 * i);
    sc_sid_step(&p, &se, x, v, dt);
    sc_sid_step(&pp, &sp, x, v, dt);
    if (fabs(se.y) > ymax) ymax = fabs(se.y);
  }
  ENSURE(isfinite(se.y) && ymax < 0.01 * dt * 2.0); // |y| <= X dt-ish
  ENSURE(!isfinite(sp.y) || fabs(sp.y) > 1e10);

  scSidParams a = appendix_params(SC_SID_EXACT), b = appendix_params(SC_SID_PAPER);
  scRigSine g = {20.0, 0.1, 0.0, 0.5, 1.0, 4096.0};
  Run ra = run_rig(&a, &g), rb = run_rig(&b, &g);
  double fmax = 0.0, dmax = 0.0;
  for (size_t i = 0; i + 1 < ra.n; ++i) {
    if (fabs(rb.f[i]) > fmax) fmax = fabs(rb.f[i]);
    if (fabs(ra.f[i] - rb.f[i]) > dmax) dmax = fabs(ra.f[i] - rb.f[i]);
  }
  ENSURE(dmax < 1e-3 * fmax);
  free_run(&ra);
  free_run(&rb);
}

// A settled state at rest stays put; from zero, a constant preload makes no
// strain integral with the exact scheme (its moving average is exact).
static void test_settled_and_constant_preload(void) {
  scSidParams p = sc_sid_default(1e5, 0.3, 2.0);
  p.omega2 = 5.0;
  scSidState s = sc_sid_state_settled(&p, 0.004);
  for (int i = 0; i < 10000; ++i) sc_sid_step(&p, &s, 0.004, 0.0, 1e-3);
  ENSURE_NEAR(s.y, 0.0, 1e-15);
  ENSURE_NEAR(s.z * p.omega2, 0.004, 1e-15);
  scSidState z = sc_sid_state_zero();
  for (int i = 0; i < 10000; ++i) sc_sid_step(&p, &z, 0.004, 0.0, 1e-3);
  ENSURE_NEAR(z.y, 0.0, 1e-12);
  // without the moving average the settled y is x0 / omega_1
  p.omega2 = 0.0;
  scSidState q = sc_sid_state_settled(&p, 0.004);
  ENSURE_NEAR(q.y, 0.004 / p.omega1, 1e-15);
  for (int i = 0; i < 1000; ++i) sc_sid_step(&p, &q, 0.004, 0.0, 1e-3);
  ENSURE_NEAR(q.y, 0.004 / p.omega1, 1e-12);
}

static void test_invalid_parameters_are_named(void) {
  scError err = {{0}};
  scSidParams p = sc_sid_default(1e4, -0.1, 1.0);
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "loss"));
  p = sc_sid_default(1e4, 0.1, NAN);
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "omega1"));
  p = sc_sid_default(1e4, 0.1, 1.0);
  p.omega2 = -2.0;
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "omega2"));
  p = sc_sid_default(1e4, 0.1, 1.0);
  p.stiffness = SC_SID_FIXED;
  p.fixed_ks = -1.0;
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "ks"));
  p = sc_sid_default(NAN, 0.1, 1.0);
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "k must be finite"));
  p = sc_sid_default(1e4, 0.1, 1.0);
  ENSURE(sc_sid_validate(&p, &err));
}

// The parameters' front door (sid.h): names both ways, omega2's default,
// and the caller's way of naming a parameter in a message.
static void test_names_defaults_and_naming(void) {
  for (int i = 0; sc_sid_stiffness_names[i]; ++i) {
    scSidStiffness s = SC_SID_FIXED;
    ENSURE(sc_sid_stiffness_from_name(sc_sid_stiffness_names[i], &s));
    ENSURE((int)s == i);
    ENSURE(strcmp(sc_sid_stiffness_name(s), sc_sid_stiffness_names[i]) == 0);
  }
  ENSURE(strcmp(sc_sid_stiffness_names[SC_SID_TANGENT], "tangent") == 0);
  ENSURE(sc_sid_stiffness_names[3] == NULL);
  ENSURE(sc_sid_scheme_names[SC_SID_VISCOUS] == NULL); // not offered
  static const char *const all[] = {"exact",    "paper",   "reversal",
                                    "ladder",   "tracking", "viscous"};
  for (int i = 0; i < 6; ++i) {
    scSidScheme s = SC_SID_EXACT;
    ENSURE(sc_sid_scheme_from_name(all[i], &s) && (int)s == i);
    ENSURE(strcmp(sc_sid_scheme_name(s), all[i]) == 0);
  }
  scSidScheme keep = SC_SID_PAPER;
  scSidStiffness keep2 = SC_SID_TANGENT;
  ENSURE(!sc_sid_scheme_from_name("euler", &keep) && keep == SC_SID_PAPER);
  ENSURE(!sc_sid_stiffness_from_name(NULL, &keep2) && keep2 == SC_SID_TANGENT);
  ENSURE(sc_sid_scheme_name((scSidScheme)7) == NULL);
  scSidParams trk = sc_sid_default(1e4, 0.1, 0.0);
  trk.scheme = SC_SID_TRACKING; // needs the lowest frequency it tracks
  scError terr = {{0}};
  ENSURE(!sc_sid_validate(&trk, &terr) && strstr(terr.message, "omega1"));
  ENSURE(sc_sid_stiffness_name((scSidStiffness)-1) == NULL);

  scSidParams p = sc_sid_default(1e4, 0.1, 3.0);
  ENSURE(p.omega2 == 3.0);
  p.omega2 = SC_SID_UNSET;
  sc_sid_fill_defaults(&p);
  ENSURE(p.omega2 == 3.0);
  p.omega2 = 0.0; // given: 0 switches the moving average off, stays
  sc_sid_fill_defaults(&p);
  ENSURE(p.omega2 == 0.0);

  scError err = {{0}};
  p.omega2 = SC_SID_UNSET; // not filled: not valid
  ENSURE(!sc_sid_validate(&p, &err) && strstr(err.message, "omega2"));
  p.omega2 = -1.0;
  ENSURE(!sc_sid_validate_as(&p, "'", "'", &err));
  ENSURE(strcmp(err.message, "'omega2' must be >= 0 (got -1)") == 0);
  ENSURE(!sc_sid_validate_as(&p, "option --", "", &err));
  ENSURE(strcmp(err.message, "option --omega2 must be >= 0 (got -1)") == 0);
  ENSURE(!sc_sid_validate(&p, &err));
  ENSURE(strcmp(err.message, "omega2 must be >= 0 (got -1)") == 0);
  p = sc_sid_default(-5.0, 0.1, 1.0);
  ENSURE(!sc_sid_validate_as(&p, "option --", "", &err));
  ENSURE(strcmp(err.message, "option --k must be >= 0 (got -5)") == 0);
  p = sc_sid_default(5.0, 0.1, 1.0);
  p.stiffness = SC_SID_FIXED;
  p.fixed_ks = -2.0;
  ENSURE(!sc_sid_validate_as(&p, "'", "'", &err));
  ENSURE(strcmp(err.message, "'ks' must be >= 0 (got -2)") == 0);
}

// SC_SID_VISCOUS, the benchmarks' baseline: f = spl(x) + c v with c =
// k_s(0) tg(phi) / (2 pi 10 Hz), no y or z; with a stop, spl(x) keeps it.
static void test_viscous_baseline(void) {
  scError err = {{0}};
  scSidParams p = sc_sid_default(2e4, 0.2, 6.0);
  p.scheme = SC_SID_VISCOUS;
  p.curve.compression.enabled = true;
  p.curve.compression.gap = 0.01;
  p.curve.compression.coef = 1e6;
  p.curve.compression.exponent = 2.0;
  ENSURE(sc_sid_validate(&p, &err));
  double c = 2e4 * 0.2 / (2.0 * M_PI * 10.0);
  ENSURE_NEAR(SC_SID_VISCOUS_OMEGA, 2.0 * M_PI * 10.0, 1e-12);
  scSidState s = sc_sid_state_zero();
  scSidForce f = sc_sid_step(&p, &s, 0.005, 0.3, 1e-4);
  ENSURE_NEAR(f.spring, 2e4 * 0.005, 1e-9);
  ENSURE_NEAR(f.damping, c * 0.3, 1e-9);
  ENSURE_NEAR(f.total, f.spring + f.damping, 1e-12);
  f = sc_sid_step(&p, &s, 0.02, -0.1, 1e-4); // in the stop: c unchanged
  ENSURE_NEAR(f.spring, 2e4 * 0.02 + 1e6 * 0.01 * 0.01, 1e-9);
  ENSURE_NEAR(f.damping, -c * 0.1, 1e-9);
  ENSURE(s.y == 0.0 && s.z == 0.0);
  ENSURE_NEAR(s.t, 2e-4, 1e-15);
  s = sc_sid_state_settled(&p, 0.003);
  f = sc_sid_step(&p, &s, 0.003, 0.0, 1e-4); // at rest: the spring only
  ENSURE(f.damping == 0.0);
}

// The settle's step (sc_sid_relax_step): whatever the scheme, the
// backbone and a viscous c v with c = k_s(x) tg(phi) / (2 pi 10 Hz), k_s
// at the deflection (in a stop the secant's); the state is not stepped
// (y, z and the element time stay), so the settle leaves no memory.
static void test_relax_step_is_viscous(void) {
  const scSidScheme schemes[] = {SC_SID_EXACT, SC_SID_TRACKING,
                                 SC_SID_REVERSAL, SC_SID_LADDER};
  for (size_t i = 0; i < sizeof schemes / sizeof *schemes; ++i) {
    scSidParams p = appendix_params(schemes[i]);
    scSidState s = sc_sid_state_settled(&p, 0.01);
    s.y = 1e-3; // a memory the paper's law would damp with
    scSidState before = s;
    double x = 0.05, v = -0.2; // 0.02 into the stop
    double spring = sc_curve_force(&p.curve, x);
    double ks = spring / x; // the secant (the curve has no force at 0)
    scSidForce f = sc_sid_relax_step(&p, &s, x, v);
    ENSURE_NEAR(f.spring, spring, 1e-9 * fabs(spring));
    ENSURE_NEAR(f.damping, ks * p.loss / SC_SID_VISCOUS_OMEGA * v,
                1e-12 * ks);
    ENSURE_NEAR(f.total, f.spring + f.damping, 1e-12 * fabs(spring));
    ENSURE(s.y == before.y && s.z == before.z && s.t == before.t);
    f = sc_sid_relax_step(&p, &s, x, 0.0); // at rest: the spring only
    ENSURE(f.damping == 0.0);
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_frequency_independence_of_nonlinear_loop, filter);
  RUN_TEST(test_linear_loop_energy_and_loss_angle, filter);
  RUN_TEST(test_preload_needs_moving_average, filter);
  RUN_TEST(test_table_reproduces_stop_loop_energy, filter);
  RUN_TEST(test_sign_zero_and_secant_limit, filter);
  RUN_TEST(test_schemes_stability_and_agreement, filter);
  RUN_TEST(test_settled_and_constant_preload, filter);
  RUN_TEST(test_invalid_parameters_are_named, filter);
  RUN_TEST(test_viscous_baseline, filter);
  RUN_TEST(test_relax_step_is_viscous, filter);
  RUN_TEST(test_names_defaults_and_naming, filter);
  TEST_MAIN_END();
}
