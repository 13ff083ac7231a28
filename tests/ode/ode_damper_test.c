// The shock absorber on ODE: a mass on a slider with a linear damper decays
// as exp(-c t / m) within the explicit step's first-order error; the force
// of an asymmetric curve in rebound and compression; F(v) v >= 0 on a
// pitching body; the stability limit c dt / m < 2; init errors.
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/damper.h"
#include "../test.h"
#include "ode_util.h"

// Rebound (negative rate) softer than compression, digressive above 0.1.
static const double kV[] = {-1.0, -0.1, 0.0, 0.1, 1.0};     // m/s
static const double kF[] = {-900.0, -300.0, 0.0, 600.0, 1500.0}; // N

static scCurve asym_curve(void) {
  scCurve c;
  scError err = {{0}};
  if (!sc_curve_table(&c, kV, kF, 5, &err)) fprintf(stderr, "%s\n", err.message);
  return c;
}

static void test_linear_decay_is_exponential(void) {
  const double m = 2.0, c = 40.0, dt = 1e-4, v0 = 1.0;
  Slider1 s = slider1_create(m);
  scCurve lin = sc_curve_linear(c);
  scOdeDamper d;
  scError err = {{0}};
  ENSURE(sc_ode_damper_init(&d, s.joint, &lin, &err));
  dBodySetLinearVel(s.body, 0, 0, v0);
  double worst = 0.0, worst_discrete = 0.0, r = c * dt / m;
  int n = 5000; // t = 0.5 s, c t / m = 10
  for (int i = 1; i <= n; ++i) {
    sc_ode_damper_apply(&d, dt);
    dWorldStep(s.world, dt);
    double v = dBodyGetLinearVel(s.body)[2], t = i * dt;
    double exact = v0 * exp(-c * t / m), euler = v0 * pow(1.0 - r, i);
    worst = fmax(worst, fabs(v / exact - 1.0));
    worst_discrete = fmax(worst_discrete, fabs(v / euler - 1.0));
  }
  // Explicit Euler: v_n = v0 (1 - c dt / m)^n, relative error to the
  // exponential n r^2 / 2 = (c t / m) (c dt / m) / 2 at the end.
  double bound = (c * n * dt / m) * r / 2.0;
  printf("  v / exp(-c t/m) - 1 up to %.3g (first-order bound %.3g); "
         "against (1 - c dt/m)^n %.2g\n", worst, bound, worst_discrete);
  ENSURE(worst <= 1.05 * bound);
  ENSURE(worst_discrete < 1e-9);
  ENSURE_REL(sc_ode_damper_mass(&d), m, 1e-12);
  ENSURE_REL(sc_ode_damper_dt_limit(&d), 2.0 * m / c, 1e-12);
  slider1_destroy(&s);
}

static void test_asymmetric_force_rebound_and_compression(void) {
  scCurve c = asym_curve();
  ENSURE(c.kind == SC_CURVE_TABLE);
  scError err = {{0}};
  ENSURE(sc_damper_curve_check(&c, &err));
  const double m = 50.0, dt = 1e-4;
  // Knots, between them, and beyond the ends (linear with the end slopes:
  // the end secants, unless the monotone limiter lowered them).
  const double v[] = {-2.0, -1.0, -0.3, -0.1, 0.05, 0.1, 1.0, 3.0};
  const double want[] = {-900.0 - c.slope[0], -900.0, NAN, -300.0, NAN,
                         600.0, 1500.0, 1500.0 + 2.0 * c.slope[4]};
  for (int k = 0; k < 8; ++k) {
    Slider1 s = slider1_create(m);
    scOdeDamper d;
    ENSURE(sc_ode_damper_init(&d, s.joint, &c, &err));
    dBodySetLinearVel(s.body, 0, 0, v[k]);
    sc_ode_damper_apply(&d, dt);
    dWorldStep(s.world, dt);
    double dv = dBodyGetLinearVel(s.body)[2] - v[k];
    if (!isnan(want[k])) ENSURE_NEAR(d.force, want[k], 1e-9 * fabs(want[k]));
    ENSURE(d.force * v[k] > 0.0);          // dissipates
    ENSURE_REL(dv, -d.force * dt / m, 1e-9); // -F on the body, along +axis
    printf("  v %+5.2f m/s: F %+8.2f N\n", v[k], d.force);
    slider1_destroy(&s);
  }
  // Hinge: rad/s and N m, the torque about the axis.
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  dBodyID b = dBodyCreate(w);
  dMass ms;
  dMassSetSphereTotal(&ms, 3.0, 0.2);
  dBodySetMass(b, &ms);
  dJointID h = dJointCreateHinge(w, 0);
  dJointAttach(h, b, 0);
  dJointSetHingeAnchor(h, 0, 0, 0);
  dJointSetHingeAxis(h, 0, 1, 0);
  scOdeDamper d;
  ENSURE(sc_ode_damper_init(&d, h, &c, &err));
  dBodySetAngularVel(b, 0, -0.1, 0);
  double I = 0.4 * 3.0 * 0.04;
  ENSURE_REL(sc_ode_damper_mass(&d), I, 1e-9);
  sc_ode_damper_apply(&d, dt);
  dWorldStep(w, dt);
  ENSURE_NEAR(d.force, -300.0, 1e-9);
  ENSURE_REL(dBodyGetAngularVel(b)[1] + 0.1, 300.0 * dt / I, 1e-9);
  dWorldDestroy(w);
  sc_curve_release(&c);
}

static double kinetic(dBodyID b) {
  dMass m;
  dBodyGetMass(b, &m);
  const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
  const dReal *R = dBodyGetRotation(b);
  double wb[3], e = 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i)
    wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e += 0.5 * wb[i] * m.I[i * 4 + j] * wb[j];
  return e;
}

// A car body pitching and rolling on a prismatic corner far from its COM
// (as ode_slider_rate_test): the power F(v) v >= 0 in every step and the
// energy never rises.
static void test_power_is_never_negative(void) {
  scCurve c = asym_curve();
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  dBodyID body = dBodyCreate(w), carrier = dBodyCreate(w);
  dMass m;
  dMassSetBoxTotal(&m, 950.0, 4.0, 1.7, 1.4);
  dBodySetMass(body, &m);
  dMassSetBoxTotal(&m, 28.0, 0.3, 0.3, 0.3);
  dBodySetMass(carrier, &m);
  dBodySetPosition(body, 0, 0, 0.55);
  dBodySetPosition(carrier, 1.3, 0.7, 0.3);
  dJointID sl = dJointCreateSlider(w, 0);
  dJointAttach(sl, carrier, body);
  dJointSetSliderAxis(sl, 0, 0, 1);
  dBodySetAngularVel(body, 0.2, 0.8, 0.0);
  dBodySetLinearVel(carrier, 0.0, 0.0, 0.6);
  scOdeDamper d;
  scError err = {{0}};
  ENSURE(sc_ode_damper_init(&d, sl, &c, &err));
  const double dt = 1e-4;
  double e_prev = kinetic(body) + kinetic(carrier), rises = 0.0, pmin = 1e300;
  double dissipated = 0.0;
  for (int i = 0; i < 5000; ++i) {
    sc_ode_damper_apply(&d, dt);
    pmin = fmin(pmin, d.force * d.rate);
    dissipated += d.force * d.rate * dt;
    dWorldStep(w, dt);
    double e = kinetic(body) + kinetic(carrier);
    if (e > e_prev) rises = fmax(rises, (e - e_prev) / e_prev);
    e_prev = e;
  }
  printf("  min F v %.3g W, dissipated %.4g J, largest energy rise %.2g\n",
         pmin, dissipated, rises);
  ENSURE(pmin >= 0.0);
  ENSURE(dissipated > 0.0);
  ENSURE(rises < 1e-6);
  dWorldDestroy(w);
  sc_curve_release(&c);
}

// Below the limit c dt / m < 2 the rate decays, above it it grows.
static void test_stability_limit(void) {
  const double m = 1.0, c = 1000.0;
  scCurve lin = sc_curve_linear(c);
  for (int k = 0; k < 2; ++k) {
    Slider1 s = slider1_create(m);
    scOdeDamper d;
    scError err = {{0}};
    ENSURE(sc_ode_damper_init(&d, s.joint, &lin, &err));
    double dt = (k ? 1.05 : 0.95) * sc_ode_damper_dt_limit(&d);
    dBodySetLinearVel(s.body, 0, 0, 1.0);
    for (int i = 0; i < 200; ++i) {
      sc_ode_damper_apply(&d, dt);
      dWorldStep(s.world, dt);
    }
    double v = fabs(dBodyGetLinearVel(s.body)[2]);
    printf("  c dt / m = %.2f: |v| after 200 steps %.3g m/s\n", c * dt / m, v);
    ENSURE(k ? v > 1.0 : v < 1e-3);
    slider1_destroy(&s);
  }
  // The cubic's tangent can exceed every secant: the limit uses it.
  scCurve t = asym_curve();
  double worst = 0.0, tan;
  for (int i = 0; i <= 200000; ++i) {
    sc_curve_eval(&t, -1.5 + 3.0 * i / 200000.0, &tan);
    worst = fmax(worst, tan);
  }
  printf("  max slope %.6g N s/m (sampled %.6g)\n",
         sc_damper_curve_max_slope(&t), worst);
  ENSURE_REL(sc_damper_curve_max_slope(&t), worst, 1e-6);
  sc_curve_release(&t);
}

static void test_init_errors(void) {
  Slider1 s = slider1_create(1.0);
  scOdeDamper d;
  scError err = {{0}};
  scCurve lin = sc_curve_linear(10.0);
  ENSURE(!sc_ode_damper_init(&d, 0, &lin, &err));
  ENSURE(strstr(err.message, "damper: joint is 0"));
  ENSURE(!sc_ode_damper_init(&d, s.joint, NULL, &err));
  dJointID ball = dJointCreateBall(s.world, 0);
  ENSURE(!sc_ode_damper_init(&d, ball, &lin, &err));
  ENSURE(strstr(err.message, "hinge or a slider"));
  const double v[] = {-1, 1}, f[] = {-100, 300}; // F(0) = 100
  scCurve off;
  ENSURE(sc_curve_table(&off, v, f, 2, &err));
  ENSURE(!sc_ode_damper_init(&d, s.joint, &off, &err));
  ENSURE(strstr(err.message, "pass through 0:0"));
  sc_curve_release(&off);
  const double v2[] = {-1, 0, 1}, f2[] = {-100, 0, -50};
  ENSURE(sc_curve_table(&off, v2, f2, 3, &err));
  ENSURE(!sc_ode_damper_init(&d, s.joint, &off, &err));
  ENSURE(strstr(err.message, "must not decrease"));
  printf("  %s\n", err.message);
  sc_curve_release(&off);
  lin.compression.enabled = true, lin.compression.exponent = 2.0;
  ENSURE(!sc_ode_damper_init(&d, s.joint, &lin, &err));
  slider1_destroy(&s);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_linear_decay_is_exponential, filter);
  RUN_TEST(test_asymmetric_force_rebound_and_compression, filter);
  RUN_TEST(test_power_is_never_negative, filter);
  RUN_TEST(test_stability_limit, filter);
  RUN_TEST(test_init_errors, filter);
  dCloseODE();
  TEST_MAIN_END();
}
