// The tire's ODE face on a kinematic wheel (a treadmill: the wheel's
// velocities are prescribed and the world is not stepped, so the slips are
// exactly known): the load from the radial spring, Fx and Fy in steady
// state against the law's curves, the friction circle, and the relaxation
// time constant sigma / V.
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/tire.h"
#include "test.h"

static const double kDt = 1e-4;

typedef struct Rig {
  dWorldID world;
  dBodyID wheel;
  scTireParams p;
  scOdeTire tire;
  double rho; // loaded radius = hub height [m]
} Rig;

// A wheel (axle +y) with its hub at the height that gives load fz on a
// flat road (normal +z).
static void rig_init(Rig *r, double fz, double damping_x) {
  r->world = dWorldCreate();
  r->wheel = dBodyCreate(r->world);
  dBodySetKinematic(r->wheel);
  r->p = sc_tire_default_params();
  r->p.damping_x = damping_x;
  r->p.rolling = 0.0;
  r->rho = r->p.radius - fz / r->p.kz;
  dBodySetPosition(r->wheel, 0, 0, r->rho);
  const double axle[3] = {0, 1, 0}, n[3] = {0, 0, 1};
  const char *why = "";
  if (!sc_ode_tire_init(&r->tire, r->wheel, axle, n, 0.0, &r->p, &why))
    fprintf(stderr, "init: %s\n", why);
}

// Hub velocity (vx, vy) and the spin giving slip ratio kappa.
static void rig_set(Rig *r, double vx, double vy, double kappa) {
  dBodySetLinearVel(r->wheel, vx, vy, 0);
  dBodySetAngularVel(r->wheel, 0, vx * (1.0 + kappa) / r->rho, 0);
}

static void rig_run(Rig *r, double t) {
  long n = lround(t / kDt);
  for (long i = 0; i < n; ++i) sc_ode_tire_apply(&r->tire, kDt);
}

static void test_load_and_force_on_body(void) {
  Rig r;
  rig_init(&r, 4000.0, 0.0);
  rig_set(&r, 10.0, 0.0, 0.05);
  rig_run(&r, 0.5);
  dBodySetForce(r.wheel, 0, 0, 0);
  dBodySetTorque(r.wheel, 0, 0, 0);
  sc_ode_tire_apply(&r.tire, kDt);
  const dReal *f = dBodyGetForce(r.wheel);
  const dReal *tq = dBodyGetTorque(r.wheel);
  const scTireState *st = &r.tire.state;
  printf("  load %.6f N (4000), fx %.3f N, body force %.3f %.3f %.3f, "
         "torque y %.3f N m (-fx rho = %.3f)\n", st->load, st->fx, f[0], f[1],
         f[2], tq[1], -st->fx * r.rho);
  ENSURE_REL(st->load, 4000.0, 1e-9);
  ENSURE_NEAR(f[0], st->fx, 1e-9);
  ENSURE_NEAR(f[2], st->load, 1e-9);
  // The force acts at the contact point, rho below the hub: about the axle
  // it brakes a driving wheel.
  ENSURE_REL(tq[1], -st->fx * r.rho, 1e-9);
  dWorldDestroy(r.world);
}

static void test_fx_curve(void) {
  static const double kappa[] = {-0.5, -0.15, -0.05, -0.01, 0.0,
                                 0.005, 0.02, 0.08, 0.2, 0.6};
  const double fz = 4000.0;
  double worst = 0.0;
  for (size_t i = 0; i < sizeof kappa / sizeof kappa[0]; ++i) {
    Rig r;
    rig_init(&r, fz, 500.0); // the damping acts only while u changes
    rig_set(&r, 10.0, 0.0, kappa[i]);
    rig_run(&r, 1.0); // 33 sigma / V: the lag has died out
    double want = sc_tire_fx(&r.p, kappa[i], fz);
    printf("  kappa %+.3f: Fx %10.3f N, law %10.3f N, lagged slip %+.6f\n",
           kappa[i], r.tire.state.fx, want, r.tire.state.kappa);
    worst = fmax(worst, fabs(r.tire.state.fx - want));
    ENSURE(fabs(r.tire.state.fx) <= r.p.mu * fz * (1.0 + 1e-12));
    dWorldDestroy(r.world);
  }
  printf("  worst |Fx - law| %.3g N\n", worst);
  ENSURE(worst < 1e-6 * fz);
  // The curve itself: slope cx Fz at 0, peak mu Fz.
  scTireParams p = sc_tire_default_params();
  double slope = (sc_tire_fx(&p, 1e-7, fz) - sc_tire_fx(&p, -1e-7, fz)) / 2e-7;
  ENSURE_REL(slope, p.cx * fz, 1e-6);
  double peak = 0.0;
  for (int i = 1; i < 10000; ++i) peak = fmax(peak, sc_tire_fx(&p, i * 1e-4, fz));
  ENSURE_REL(peak, p.mu * fz, 1e-6);
}

static void test_fy_curve_and_circle(void) {
  const double fz = 3000.0, V = 15.0;
  static const double alpha[] = {-0.2, -0.03, 0.01, 0.1};
  for (size_t i = 0; i < sizeof alpha / sizeof alpha[0]; ++i) {
    Rig r;
    rig_init(&r, fz, 0.0);
    // Sliding sideways at V tan(alpha) to -y: the slip angle is alpha.
    rig_set(&r, V, -V * tan(alpha[i]), 0.0);
    rig_run(&r, 1.5);
    double want = sc_tire_fy(&r.p, alpha[i], fz);
    printf("  alpha %+.3f: Fy %10.3f N, law %10.3f N\n", alpha[i],
           r.tire.state.fy, want);
    ENSURE_NEAR(r.tire.state.alpha, alpha[i], 1e-9 * fabs(alpha[i]) + 1e-12);
    ENSURE_NEAR(r.tire.state.fy, want, 1e-6 * fz);
    dWorldDestroy(r.world);
  }
  // Combined: braking hard while sliding sideways stays inside mu Fz.
  Rig r;
  rig_init(&r, fz, 0.0);
  rig_set(&r, V, -V * tan(0.15), -0.2);
  rig_run(&r, 0.5);
  double f = hypot(r.tire.state.fx, r.tire.state.fy);
  printf("  combined: Fx %.1f, Fy %.1f, |F| %.3f N, mu Fz %.1f\n",
         r.tire.state.fx, r.tire.state.fy, f, r.p.mu * fz);
  ENSURE(f <= r.p.mu * fz * (1.0 + 1e-12));
  ENSURE(r.tire.state.fx < 0.0 && r.tire.state.fy > 0.0);
  dWorldDestroy(r.world);
}

// Time for the force to reach 1 - 1/e of its final value after a step of
// slip; the first-order lag has tau = sigma / V.
static double rise_time(Rig *r, double V, double kappa, double vy,
                        double *final) {
  rig_set(r, V, 0.0, 0.0);
  rig_run(r, 0.5);
  rig_set(r, V, vy, kappa);
  double t = 0.0, prev = 0.0, f = 0.0, t63 = -1.0;
  double target = (1.0 - exp(-1.0));
  double want = vy != 0.0 ? sc_tire_fy(&r->p, atan(-vy / V), 4000.0)
                          : sc_tire_fx(&r->p, kappa, 4000.0);
  for (int i = 0; i < 20000; ++i) {
    sc_ode_tire_apply(&r->tire, kDt);
    t += kDt;
    f = vy != 0.0 ? r->tire.state.fy : r->tire.state.fx;
    if (t63 < 0.0 && f >= target * want) // interpolate within the step
      t63 = t - kDt * (f - target * want) / (f - prev);
    prev = f;
  }
  *final = f;
  return t63;
}

static void test_relaxation_time_constant(void) {
  static const double speeds[] = {5.0, 10.0, 25.0};
  for (size_t i = 0; i < 3; ++i) {
    Rig r;
    rig_init(&r, 4000.0, 0.0);
    double V = speeds[i], fin = 0.0;
    // Small slip: the linear range, where the force follows the lagged slip.
    double t63 = rise_time(&r, V, 0.002, 0.0, &fin);
    double tau = r.p.sigma_x / V;
    printf("  V %4.1f m/s: Fx rises to 63%% in %.5f s, sigma_x / V = %.5f s "
           "(%+.2f%%), final %.2f N\n", V, t63, tau, 100.0 * (t63 / tau - 1.0),
           fin);
    ENSURE_REL(t63, tau, 0.05);
    double t63y = rise_time(&r, V, 0.0, -V * 0.002, &fin);
    double tauy = r.p.sigma_y / V;
    printf("  V %4.1f m/s: Fy rises to 63%% in %.5f s, sigma_y / V = %.5f s "
           "(%+.2f%%)\n", V, t63y, tauy, 100.0 * (t63y / tauy - 1.0));
    ENSURE_REL(t63y, tauy, 0.05);
    dWorldDestroy(r.world);
  }
}

static void test_no_contact_in_air(void) {
  Rig r;
  rig_init(&r, 1000.0, 0.0);
  dBodySetPosition(r.wheel, 0, 0, r.p.radius + 0.01);
  rig_set(&r, 10.0, 0.0, 0.1);
  rig_run(&r, 0.01);
  ENSURE(r.tire.state.load == 0.0 && r.tire.state.fx == 0.0);
  scTireParams bad = sc_tire_default_params();
  bad.kz = -1.0;
  ENSURE(*sc_tire_validate(&bad) != '\0');
  dWorldDestroy(r.world);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_load_and_force_on_body, filter);
  RUN_TEST(test_fx_curve, filter);
  RUN_TEST(test_fy_curve_and_circle, filter);
  RUN_TEST(test_relaxation_time_constant, filter);
  RUN_TEST(test_no_contact_in_air, filter);
  dCloseODE();
  TEST_MAIN_END();
}
