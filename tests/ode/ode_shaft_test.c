// The half-shaft on free bodies (no gravity): torque = k twist along s,
// momentum, energy with the SID damping, the twist of a shaft at an angle
// over thousands of turns, and init errors.
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/ode_shaft.h"
#include "test.h"

// A body with isotropic inertia i [kg m^2] (ODE's step then conserves the
// angular momentum and each body's energy change is tau . mean(w) dt).
static dBodyID ball(dWorldID w, double i, const double pos[3]) {
  dBodyID b = dBodyCreate(w);
  dMass m;
  dMassSetZero(&m);
  dMassSetParameters(&m, 1.0, 0, 0, 0, i, i, i, 0, 0, 0);
  dBodySetMass(b, &m);
  dBodySetPosition(b, pos[0], pos[1], pos[2]);
  return b;
}

static double kinetic(dBodyID b, double i) {
  const dReal *w = dBodyGetAngularVel(b);
  return 0.5 * i * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

static dWorldID world0(void) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  return w;
}

// Two coaxial bodies on x, body 2 spun against body 1: T = k x, the
// torque on each body is along s, and with exact (finite) rotations the
// twist is the relative rotation angle.
static void test_linear_torque_along_axis(void) {
  dWorldID w = world0();
  const double i1 = 0.2, i2 = 0.05, k = 1000.0, dt = 1e-4;
  dBodyID b1 = ball(w, i1, (double[]){0, 0, 0});
  dBodyID b2 = ball(w, i2, (double[]){1, 0, 0});
  dBodySetFiniteRotationMode(b1, 1);
  dBodySetFiniteRotationMode(b2, 1);
  dBodySetAngularVel(b2, 10.0, 0, 0);
  scSidParams p = sc_sid_default(k, 0.0, 2.0);
  scShaftDef d = {b1, b2, {0.1, 0, 0}, {-0.1, 0, 0}, &p};
  scOdeShaft sh;
  scError err = {{0}};
  ENSURE(sc_ode_shaft_init(&sh, &d, &err));
  double worst_k = 0, worst_dir = 0, worst_angle = 0, peak = 0;
  for (int n = 0; n < 5000; ++n) {
    sc_ode_shaft_apply(&sh, dt);
    const dReal *t1 = dBodyGetTorque(b1), *t2 = dBodyGetTorque(b2);
    double T = sh.channel.total, x = sh.channel.x;
    worst_k = fmax(worst_k, fabs(T - k * x));
    // along s = +x, equal and opposite, restoring on body 2
    worst_dir = fmax(worst_dir, fabs(t2[1]) + fabs(t2[2]) + fabs(t1[1]) +
                                    fabs(t1[2]) + fabs(t2[0] + T) +
                                    fabs(t1[0] - T));
    const dReal *q1 = dBodyGetQuaternion(b1), *q2 = dBodyGetQuaternion(b2);
    // relative rotation about x: q1^* q2 (both turn about x only)
    double rw = q1[0] * q2[0] + q1[1] * q2[1];
    double rx = q1[0] * q2[1] - q1[1] * q2[0];
    double rel = 2.0 * atan2(rx, rw);
    worst_angle = fmax(worst_angle, fabs(remainder(rel - x, 2.0 * M_PI)));
    peak = fmax(peak, fabs(x));
    dWorldStep(w, dt);
  }
  printf("  peak twist %.6f rad; |T - k x| <= %.3g N m, off-axis and "
         "balance <= %.3g N m, twist - relative angle <= %.3g rad\n", peak,
         worst_k, worst_dir, worst_angle);
  ENSURE(peak > 0.05);
  ENSURE(worst_k <= 1e-12 * k * peak);
  ENSURE(worst_dir <= 1e-12 * k * peak);
  ENSURE(worst_angle <= 1e-12);
  ENSURE_NEAR(sh.axis[0], 1.0, 1e-15);
  dWorldDestroy(w);
}

// Both bodies tumbling, the shaft at an angle, with loss: the angular
// momentum of the two bodies stays to rounding.
static void test_momentum(void) {
  dWorldID w = world0();
  const double i1 = 0.3, i2 = 0.07, dt = 1e-4;
  dBodyID b1 = ball(w, i1, (double[]){0.1, -0.2, 0.05});
  dBodyID b2 = ball(w, i2, (double[]){0.5, 0.3, 0.4});
  dBodySetAngularVel(b1, 3.0, -2.0, 5.0);
  dBodySetAngularVel(b2, -20.0, 7.0, 11.0);
  scSidParams p = sc_sid_default(800.0, 0.3, 5.0);
  scShaftDef d = {b1, b2, {0.05, 0.02, 0.1}, {-0.1, 0.0, 0.03}, &p};
  scOdeShaft sh;
  scError err = {{0}};
  ENSURE(sc_ode_shaft_init(&sh, &d, &err));
  double l0[3], worst = 0, scale = 0;
  for (int n = 0; n <= 4000; ++n) {
    const dReal *w1 = dBodyGetAngularVel(b1), *w2 = dBodyGetAngularVel(b2);
    double l[3];
    for (int c = 0; c < 3; ++c) l[c] = i1 * w1[c] + i2 * w2[c];
    if (n == 0) {
      for (int c = 0; c < 3; ++c) l0[c] = l[c];
      scale = sqrt(l0[0] * l0[0] + l0[1] * l0[1] + l0[2] * l0[2]);
    }
    for (int c = 0; c < 3; ++c) worst = fmax(worst, fabs(l[c] - l0[c]));
    sc_ode_shaft_apply(&sh, dt);
    dWorldStep(w, dt);
  }
  printf("  |dL| / |L| <= %.3g over 4000 steps (twist %.4f rad at the end, "
         "axis moved)\n", worst / scale, sh.channel.x);
  ENSURE(worst <= 1e-13 * scale);
  dWorldDestroy(w);
}

// Coaxial bodies oscillating with loss: the damping work equals the loss of
// the step's modified energy KE + k x^2/2 - dt k x v/2 (symplectic Euler's
// conserved energy for the spring), to rounding.
static void test_energy(void) {
  dWorldID w = world0();
  const double i1 = 0.2, i2 = 0.05, k = 1000.0, dt = 1e-4;
  dBodyID b1 = ball(w, i1, (double[]){0, 0, 0});
  dBodyID b2 = ball(w, i2, (double[]){0, 0, 0.8});
  dBodySetAngularVel(b1, 0, 0, -4.0);
  dBodySetAngularVel(b2, 0, 0, 16.0);
  scSidParams p = sc_sid_default(k, 0.3, 8.0);
  scShaftDef d = {b1, b2, {0, 0, 0.1}, {0, 0, -0.1}, &p};
  scOdeShaft sh;
  scError err = {{0}};
  ENSURE(sc_ode_shaft_init(&sh, &d, &err));
  double e0 = 0, e = 0;
  for (int n = 0; n <= 20000; ++n) {
    sc_ode_shaft_apply(&sh, dt);
    double x = sh.channel.x, v = sh.channel.v;
    e = kinetic(b1, i1) + kinetic(b2, i2) + 0.5 * k * x * x -
        0.5 * dt * k * x * v;
    if (n == 0) e0 = e;
    dWorldStep(w, dt);
  }
  printf("  modified energy %.9f -> %.9f J: loss %.12f J, damping work "
         "%.12f J (rel. diff %.2g)\n", e0, e, e0 - e, sh.dissipated,
         (e0 - e - sh.dissipated) / (e0 - e));
  ENSURE(sh.dissipated > 0.2 * e0); // it damps
  ENSURE_REL(sh.dissipated, e0 - e, 1e-9);
  dWorldDestroy(w);
}

// A shaft along (1, 2, 3)/|.|, bodies turned so that s is along none of
// their axes. Body 1 turns about an axis normal to s (no twist), body 2
// 100 turns about s: twist 200 pi. Then both turn 2000 turns about s,
// body 2 0.01 rad/s faster: twist 0.1 rad.
static void twist_at_angle(double w1_along, double w1_normal, double w2,
                           int steps, double dt, double *twist) {
  dWorldID w = world0();
  double s[3] = {1, 2, 3}, n = sqrt(14.0);
  for (int c = 0; c < 3; ++c) s[c] /= n;
  double u[3] = {s[1], -s[0], 0}; // normal to s
  double un = sqrt(u[0] * u[0] + u[1] * u[1]);
  u[0] /= un;
  u[1] /= un;
  dBodyID b1 = ball(w, 0.1, (double[]){0.2, 0.1, -0.3});
  double c2[3];
  for (int c = 0; c < 3; ++c) c2[c] = 0.2 * (c == 0) + 0.1 * (c == 1) -
                                      0.3 * (c == 2) + 0.6 * s[c];
  dBodyID b2 = ball(w, 0.04, c2);
  dQuaternion q1 = {0.8, 0.2, -0.4, 0.4}, q2 = {0.3, -0.5, 0.7, 0.4};
  dNormalize4(q1);
  dNormalize4(q2);
  dBodySetQuaternion(b1, q1);
  dBodySetQuaternion(b2, q2);
  dBodySetAngularVel(b1, w1_along * s[0] + w1_normal * u[0],
                     w1_along * s[1] + w1_normal * u[1],
                     w1_along * s[2] + w1_normal * u[2]);
  dBodySetAngularVel(b2, w2 * s[0], w2 * s[1], w2 * s[2]);
  scSidParams p = sc_sid_default(0.0, 0.0, 2.0);
  scShaftDef d = {b1, b2, {0, 0, 0}, {0, 0, 0}, &p};
  // point 2 on the line, 0.25 m beyond body 2's centre (moves not at all)
  dVector3 p2;
  dBodyVectorFromWorld(b2, 0.25 * s[0], 0.25 * s[1], 0.25 * s[2], p2);
  for (int c = 0; c < 3; ++c) d.point2[c] = p2[c];
  scOdeShaft sh;
  scError err = {{0}};
  *twist = NAN;
  if (!sc_ode_shaft_init(&sh, &d, &err)) return;
  for (int i = 0; i <= steps; ++i) {
    sc_ode_shaft_apply(&sh, dt);
    if (i < steps) dWorldStep(w, dt);
  }
  *twist = sh.channel.x;
  dWorldDestroy(w);
}

static void test_twist_at_angle(void) {
  const double dt = 1e-3;
  const int steps = 10000;
  double twist;
  twist_at_angle(0.0, 7.0, 200.0 * M_PI / (steps * dt), steps, dt, &twist);
  printf("  100 turns of body 2 about s: twist %.12f rad (200 pi = %.12f), "
         "rel. %.2g\n", twist, 200.0 * M_PI, twist / (200.0 * M_PI) - 1.0);
  ENSURE_REL(twist, 200.0 * M_PI, 1e-9);
  double wheel = 2000.0 * 2.0 * M_PI / (steps * dt); // 2000 turns
  twist_at_angle(wheel, 3.0, wheel + 0.01, steps, dt, &twist);
  printf("  both 2000 turns about s, body 2 0.01 rad/s faster: twist %.12f "
         "rad (0.1): off by %.2g rad in 12566 rad turned\n", twist,
         twist - 0.1);
  // rounding of the bodies' rotation at 1257 rad/s moves s by ~1e-12
  ENSURE_NEAR(twist, 0.1, 1e-9);
}

static void test_init_errors(void) {
  dWorldID w = world0();
  dBodyID b1 = ball(w, 0.1, (double[]){0, 0, 0});
  dBodyID b2 = ball(w, 0.1, (double[]){1, 0, 0});
  scSidParams p = sc_sid_default(100.0, 0.1, 2.0), bad = p;
  bad.loss = -1.0;
  scOdeShaft sh;
  scError err = {{0}};
  scShaftDef d = {b1, 0, {0, 0, 0}, {0, 0, 0}, &p};
  ENSURE(!sc_ode_shaft_init(&sh, &d, &err));
  ENSURE(strstr(err.message, "body2 must not be 0"));
  d.body2 = b1;
  ENSURE(!sc_ode_shaft_init(&sh, &d, &err));
  ENSURE(strstr(err.message, "same body"));
  d.body2 = b2;
  d.point2[0] = -1.0; // on point 1
  ENSURE(!sc_ode_shaft_init(&sh, &d, &err));
  ENSURE(strstr(err.message, "coincide"));
  d.point2[0] = NAN;
  ENSURE(!sc_ode_shaft_init(&sh, &d, &err));
  ENSURE(strstr(err.message, "point2[0] is not finite"));
  d.point2[0] = 0.0;
  d.params = &bad;
  ENSURE(!sc_ode_shaft_init(&sh, &d, &err));
  ENSURE(strstr(err.message, "shaft: ") && strstr(err.message, "loss"));
  d.params = &p;
  d.body1 = 0; // the world: point 1 in world coordinates
  ENSURE(sc_ode_shaft_init(&sh, &d, &err));
  scForceRegistry *r = sc_force_registry_create();
  ENSURE(sc_force_registry_add_shaft(r, "halfshaft", &sh) == 0);
  ENSURE(strcmp(sc_force_registry_channel_name(r, 0, 0), "twist") == 0);
  ENSURE(sc_force_registry_channel_kind(r, 0, 0) == SC_CHANNEL_ANGULAR);
  sc_force_registry_destroy(r);
  dWorldDestroy(w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_linear_torque_along_axis, filter);
  RUN_TEST(test_momentum, filter);
  RUN_TEST(test_energy, filter);
  RUN_TEST(test_twist_at_angle, filter);
  RUN_TEST(test_init_errors, filter);
  dCloseODE();
  TEST_MAIN_END();
}
