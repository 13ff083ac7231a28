// The vehicle probes on vehicles/car_chassis.urdf (a free root body with
// tires): at rest speed and accelerations are ~0; driven by a torque on the
// front wheels, accel_x is the time derivative of the recorded speed (plus
// the turning of the body's x axis over the step) and within what the
// drive force, less at most the rolling resistance, gives the car's mass
// and its wheels' spin inertia.
#include <stdio.h>

#include "sidcar/pose.h"
#include "sidcar/sim.h"
#include "../test.h"

static const char *kCar = SIDCAR_SOURCE_DIR "/vehicles/car_chassis.urdf";

typedef struct Probes {
  const double *speed, *ax, *ay, *az, *pitch;
} Probes;

static const double *probe(const scSim *s, const char *name) {
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), name) == 0)
      return sc_sim_probe_source(s, i);
  return NULL;
}

static scSim *make(scModel **m, Probes *p) {
  scError err = {{0}};
  *m = sc_model_load_urdf(kCar, NULL, &err);
  if (!*m) {
    fprintf(stderr, "%s\n", err.message);
    return NULL;
  }
  scSimOptions o = sc_sim_default_options();
  o.ground = true;
  scSim *s = sc_sim_create(*m, &o, &err);
  if (!s || !sc_sim_settle(s, &err)) {
    fprintf(stderr, "%s\n", err.message);
    sc_sim_destroy(s);
    return NULL;
  }
  p->speed = probe(s, "vehicle.speed[m/s]");
  p->ax = probe(s, "vehicle.accel_x[m/s^2]");
  p->ay = probe(s, "vehicle.accel_y[m/s^2]");
  p->az = probe(s, "vehicle.accel_z[m/s^2]");
  p->pitch = probe(s, "vehicle.pitch[rad]");
  return s;
}

static void test_at_rest(void) {
  scModel *m = NULL;
  Probes p;
  scSim *s = make(&m, &p);
  ENSURE(s);
  ENSURE(p.speed && p.ax && p.ay && p.az && p.pitch);
  scError err = {{0}};
  double worst_v = 0.0, worst_a = 0.0;
  for (int i = 0; i < 2000; ++i) {
    ENSURE(sc_sim_step(s, &err));
    worst_v = fmax(worst_v, fabs(*p.speed));
    worst_a = fmax(worst_a, fmax(fabs(*p.ax), fmax(fabs(*p.ay), fabs(*p.az))));
  }
  printf("  at rest: |speed| <= %.3g m/s, |accel| <= %.3g m/s^2, pitch "
         "%.3g rad\n", worst_v, worst_a, *p.pitch);
  ENSURE(worst_v < 1e-4);
  ENSURE(worst_a < 1e-2);
  ENSURE(fabs(*p.pitch) < 0.01);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_driven_accel_is_dspeed_dt(void) {
  scModel *m = NULL;
  Probes p;
  scSim *s = make(&m, &p);
  ENSURE(s);
  const double T = 150.0, dt = 1e-4; // N m on each front wheel, forward
  int wl = sc_model_link_index(m, "wheel_fl");
  int wr = sc_model_link_index(m, "wheel_fr");
  int body = sc_model_link_index(m, "body");
  ENSURE(wl >= 0 && wr >= 0 && body >= 0);
  scError err = {{0}};
  double prev = *p.speed, worst = 0.0, sum_ax = 0.0, v_late = 0.0;
  double x_prev[3], v_prev[3] = {0, 0, 0};
  scPose bp = sc_sim_link_pose(s, body);
  sc_quat_rotate(bp.q, (double[3]){1, 0, 0}, x_prev);
  int n = 5000;
  for (int i = 0; i < n; ++i) {
    // Forward rolling is about +y for a wheel on axis y (x forward, z up).
    double tq[3];
    for (int w = 0; w < 2; ++w) {
      scPose wp = sc_sim_link_pose(s, w ? wr : wl);
      sc_quat_rotate(wp.q, (double[3]){0, T, 0}, tq);
      sc_sim_add_link_torque(s, w ? wr : wl, tq);
    }
    if (i == n - 1000) v_late = *p.speed;
    ENSURE(sc_sim_step(s, &err));
    double x[3], vel[3];
    bp = sc_sim_link_pose(s, body);
    sc_quat_rotate(bp.q, (double[3]){1, 0, 0}, x);
    sc_sim_body_motion(s, m->link[body].body, NULL, vel, NULL);
    // Over a step, d(v.x) = dv.x + v_prev.dx: accel_x and the axis' turn.
    double turn = 0.0;
    for (int k = 0; k < 3; ++k) turn += v_prev[k] * (x[k] - x_prev[k]) / dt;
    double fd = (*p.speed - prev) / dt;
    worst = fmax(worst, fabs(fd - *p.ax - turn));
    if (i >= n - 1000) sum_ax += *p.ax; // rolling resistance fully in
    prev = *p.speed;
    memcpy(x_prev, x, sizeof x);
    memcpy(v_prev, vel, sizeof vel);
  }
  // Drive force 2 T / r on the mass plus the wheels' spin inertia,
  // less rolling resistance.
  double mass = 0.0;
  for (int b = 0; b < m->nbody; ++b) mass += m->body[b].mass;
  double r = m->tire[0].params.radius, iw = 0.85;
  double want = (2.0 * T / r - m->tire[0].params.rolling * mass * 9.81) /
                (mass + 4.0 * iw / (r * r));
  double mean = sum_ax / 1000;
  printf("  driven: speed %.4f m/s after %.2f s; accel_x over the last "
         "0.1 s %.4f m/s^2 (dspeed / dt %.4f; (2T/r - f W) / (m + 4 I/r^2) "
         "%.4f); max |dv/dt - accel_x - turn| %.3g m/s^2; pitch %.4g rad\n",
         *p.speed, n * dt, mean, (*p.speed - v_late) / (1000 * dt), want,
         worst, *p.pitch);
  ENSURE(worst < 1e-6);
  ENSURE(*p.speed > 0.0);
  ENSURE_REL(mean, (*p.speed - v_late) / (1000 * dt), 1e-3);
  // Between the drive force with full rolling resistance and without
  // (the tires' relaxation lengths still build it up at this low speed).
  ENSURE(mean >= want && mean <= 2.0 * T / r / (mass + 4.0 * iw / (r * r)));
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_at_rest, filter);
  RUN_TEST(test_driven_accel_is_dspeed_dt, filter);
  TEST_MAIN_END();
}
