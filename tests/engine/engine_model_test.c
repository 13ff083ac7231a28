// The engine layer: slider-crank kinematics, the cylinder pressure model
// and its consistency with the gas torque (acceptance 3 of issue 5), the
// friction, starter and governor laws, and a rigid-crank run-up.
#include <math.h>
#include <stdio.h>

#include "sidcar/engine.h"
#include "sidcar/slider_crank.h"
#include "../test.h"

static scEngine eng;

static void init(void) {
  scEngineParams p = sc_engine_default();
  const char *why;
  if (!sc_engine_init(&eng, &p, &why)) {
    fprintf(stderr, "init: %s\n", why);
    exit(1);
  }
}

// 1.4 l, 10.5:1; TDC and BDC where they belong; ds/dalpha is the
// derivative of s.
static void test_geometry(void) {
  ENSURE_REL(eng.v_disp * 4, 1.390e-3, 1e-3);
  double s, ds;
  sc_engine_piston(&eng, 0.0, &s, &ds);
  ENSURE_NEAR(s, 0.0, 1e-15);
  ENSURE_NEAR(ds, 0.0, 1e-15);
  sc_engine_piston(&eng, M_PI, &s, NULL);
  ENSURE_NEAR(s, eng.p.stroke, 1e-15);
  ENSURE_REL((sc_engine_volume(&eng, M_PI)) / sc_engine_volume(&eng, 0),
             10.5, 1e-12);
  for (double a = -3.0; a < 3.0; a += 0.37) {
    double s1, s2;
    sc_engine_piston(&eng, a, NULL, &ds);
    sc_engine_piston(&eng, a + 1e-6, &s2, NULL);
    sc_engine_piston(&eng, a - 1e-6, &s1, NULL);
    ENSURE_NEAR(ds, (s2 - s1) / 2e-6, 1e-9);
  }
  // firing order 1-3-4-2: cylinder 3 fires half a turn after cylinder 1
  ENSURE_NEAR(eng.fire_angle[2], M_PI, 1e-15);
  ENSURE_NEAR(eng.fire_angle[3], 2 * M_PI, 1e-15);
  ENSURE_NEAR(eng.fire_angle[1], 3 * M_PI, 1e-15);
  ENSURE_NEAR(sc_engine_cyl_phase(&eng, 2, M_PI), 0.0, 1e-12);
}

// The reduced engine's slider-crank (slider_crank.h) on cylinder 1 of
// vehicles/powertrain.urdf: its piston travel is the engine layer's
// -s(alpha) (both exact, so to round-off: 1e-15 m), and every derivative
// is the central difference of the value it differentiates (h = 1e-5
// rad: truncation h^2/6 |f'''| ~ 1e-12 m, round-off 1e-16 / h ~ 1e-11:
// 1e-9 m/rad, 1e-9 /rad for the angles).
static void test_slider_crank(void) {
  scSliderCrank g = {.axis_point = {0, 0, 0}, .axis = {0, 1, 0},
                     .pin0 = {0, 0.123, 0.0378},
                     .gudgeon0 = {0, 0.123, 0.1738}, .bore = {0, 0, 1},
                     .piston_com0 = {0, 0.123, 0.1738},
                     .rod_com0 = {0, 0.123, 0.0788}};
  const char *why = "";
  ENSURE(sc_slider_crank_init(&g, &why));
  ENSURE_NEAR(g.rod_length, eng.p.conrod, 1e-15);
  const double h = 1e-5;
  for (double th = -3.0; th < 3.5; th += 0.29) {
    scSliderCrankPose k, kp, km;
    sc_slider_crank_eval(&g, th, &k);
    sc_slider_crank_eval(&g, th + h, &kp);
    sc_slider_crank_eval(&g, th - h, &km);
    double s, ds;
    sc_engine_piston(&eng, sc_engine_cyl_alpha(&eng, 0, th), &s, &ds);
    ENSURE_NEAR(k.slide, -s, 1e-15);
    ENSURE_NEAR(k.slide_d, -ds, 1e-12);
    ENSURE_NEAR(k.beta_d, (kp.beta - km.beta) / (2 * h), 1e-9);
    ENSURE_NEAR(k.beta_dd, (kp.beta_d - km.beta_d) / (2 * h), 1e-9);
    for (int i = 0; i < 3; ++i) {
      ENSURE_NEAR(k.piston_d[i], (kp.piston[i] - km.piston[i]) / (2 * h),
                  1e-9);
      ENSURE_NEAR(k.piston_dd[i],
                  (kp.piston_d[i] - km.piston_d[i]) / (2 * h), 1e-9);
      ENSURE_NEAR(k.rod_d[i], (kp.rod[i] - km.rod[i]) / (2 * h), 1e-9);
      ENSURE_NEAR(k.rod_dd[i], (kp.rod_d[i] - km.rod_d[i]) / (2 * h), 1e-9);
    }
  }
  // a bore along the crank axis is no planar mechanism
  scSliderCrank bad = g;
  bad.bore[0] = 0, bad.bore[1] = 1, bad.bore[2] = 0;
  ENSURE(!sc_slider_crank_init(&bad, &why));
}

// Motored: compression to p_man * eps^n at TDC, symmetric about TDC.
static void test_motored_pressure(void) {
  double pm = sc_engine_manifold(&eng, 0.0);
  double ptdc = sc_engine_pressure(&eng, 0.0, pm, 0.0);
  ENSURE_REL(ptdc, pm * pow(10.5, 1.3), 1e-12);
  for (double a = 0.1; a < 3.0; a += 0.3)
    ENSURE_REL(sc_engine_pressure(&eng, a, pm, 0.0),
               sc_engine_pressure(&eng, -a, pm, 0.0), 1e-12);
  ENSURE_NEAR(sc_engine_pressure(&eng, -4.0, pm, 0.0), pm, 0);
  ENSURE_NEAR(sc_engine_pressure(&eng, 4.0, pm, 0.0), eng.p.p_exhaust, 0);
}

// The classic torque formula F r sin(alpha + beta) / cos(beta), with the
// rod angle beta from sin(beta) = lambda sin(alpha): independent of s(alpha).
static double torque_classic(double p, double alpha) {
  double beta = asin(eng.lambda * sin(alpha));
  return (p - eng.p.p_ambient) * eng.area * eng.r * sin(alpha + beta) /
         cos(beta);
}

// Acceptance 3: the indicated work of a fired cycle (and a motored one),
// the loop integral of p dV over the volume, equals the integral of the
// gas torque over crank angle within 1%.
static void check_cycle(double q, double *w_out) {
  double pm = sc_engine_manifold(&eng, 0.0);
  const int n = 720 * 20;
  double h = 4 * M_PI / n, w_pdv = 0.0, w_torque = 0.0;
  for (int k = 0; k < n; ++k) {
    double a0 = -2 * M_PI + k * h, a1 = a0 + h, am = a0 + 0.5 * h;
    double pmid = sc_engine_pressure(&eng, am, pm, q);
    w_pdv += pmid * (sc_engine_volume(&eng, a1) - sc_engine_volume(&eng, a0));
    w_torque += torque_classic(pmid, am) * h;
    // the library's torque is the same function
    if (k % 97 == 0) {
      double t = sc_engine_gas_torque(&eng, pmid, am);
      if (fabs(t - torque_classic(pmid, am)) > 1e-9 * (1 + fabs(t))) {
        fprintf(stderr, "gas torque %g vs classic %g at %g\n", t,
                torque_classic(pmid, am), am);
        test_current_failed = 1;
      }
    }
  }
  printf("  q = %6.1f J: p dV %.4f J, torque x angle %.4f J (%.2e)\n", q,
         w_pdv, w_torque, fabs(w_torque / w_pdv - 1));
  *w_out = w_pdv;
  if (!(fabs(w_torque - w_pdv) <= 0.01 * fabs(w_pdv))) test_current_failed = 1;
}

static void test_indicated_work_equals_torque_integral(void) {
  double pm = sc_engine_manifold(&eng, 0.0);
  double qfull = sc_engine_heat_full(&eng, pm), w0, w1;
  check_cycle(0.0, &w0);   // motored: pumping loss only
  check_cycle(qfull, &w1); // fired
  ENSURE(!test_current_failed);
  // motored: the pumping loop (p_exhaust - p_man) V_d, negative
  ENSURE_REL(w0, -(eng.p.p_exhaust - pm) * eng.v_disp, 0.01);
  // fired: an indicated efficiency between 25 and 50 %
  double eta = (w1 - w0) / qfull;
  printf("  heat %.1f J per cylinder, indicated efficiency %.3f\n", qfull,
         eta);
  ENSURE(eta > 0.25 && eta < 0.5);
}

static void test_friction_and_starter(void) {
  double w = 800 * M_PI / 30;
  double tf = sc_engine_friction(&eng, w);
  ENSURE_REL(-tf, (0.97e5 + 0.15e5 * 0.8 + 0.05e5 * 0.64) * 4 * eng.v_disp /
                      (4 * M_PI), 1e-6);
  ENSURE(sc_engine_friction(&eng, -w) > 0);
  ENSURE_NEAR(sc_engine_friction(&eng, 0), 0, 0);
  ENSURE_REL(sc_engine_starter(&eng, true, 0), 11.0 * 12.0, 1e-12);
  ENSURE_NEAR(sc_engine_starter(&eng, false, 0), 0, 0);
  ENSURE_NEAR(sc_engine_starter(&eng, true, 300 * M_PI / 30), 0, 0);
  ENSURE_NEAR(sc_engine_starter(&eng, true, 400 * M_PI / 30), 0, 0);
  ENSURE_REL(sc_engine_starter(&eng, true, 125 * M_PI / 30), 66.0, 1e-12);
}

// A rigid crank of inertia J: cranking speed, first firing and idle
// within +-30 rpm < 2 s later (the ODE model's test is in tests/sim).
static void test_rigid_crank_start(void) {
  double J = 0.16, dt = 1e-4, th = 0, w = 0;
  scEngineState st;
  sc_engine_state_reset(&st);
  scEngineOutputs o;
  double t_fire = -1, crank_min = 1e9, crank_max = 0, settle_t = -1;
  double idle = eng.p.idle_speed * 30 / M_PI;
  for (long i = 0; i < 50000; ++i) {
    double t = i * dt;
    scEngineInputs in = {t < 1.0, t > 0.4, 0.0, 1.0, 0.0};
    sc_engine_update(&eng, &st, &in, th, w, dt, &o);
    double tq = o.gas_torque + o.starter_torque + o.friction_torque;
    w += tq / J * dt;
    th += w * dt;
    double rpm = w * 30 / M_PI;
    if (t > 0.25 && t < 0.4) {
      crank_min = fmin(crank_min, rpm);
      crank_max = fmax(crank_max, rpm);
    }
    if (st.fired && t_fire < 0) t_fire = t;
    if (t_fire >= 0 && fabs(rpm - idle) > 30) settle_t = -1;
    else if (t_fire >= 0 && settle_t < 0) settle_t = t;
  }
  printf("  cranking %.0f..%.0f rpm, first firing %.3f s, within 30 rpm "
         "of idle from %.3f s, final %.1f rpm, fuel %.3f\n", crank_min,
         crank_max, t_fire, settle_t, w * 30 / M_PI, st.fuel);
  ENSURE(crank_min > 100 && crank_max < 350);
  ENSURE(t_fire > 0.4 && t_fire < 0.5);
  ENSURE(settle_t > 0 && settle_t - t_fire < 2.0);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  init();
  RUN_TEST(test_geometry, filter);
  RUN_TEST(test_slider_crank, filter);
  RUN_TEST(test_motored_pressure, filter);
  RUN_TEST(test_indicated_work_equals_torque_integral, filter);
  RUN_TEST(test_friction_and_starter, filter);
  RUN_TEST(test_rigid_crank_start, filter);
  TEST_MAIN_END();
}
