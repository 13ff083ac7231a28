// sidcar:shaft and sidcar:brake built from a URDF: a half-shaft from a side
// gear to a wheel (both hinged to the world) oscillates at
// sqrt(k (1/I1 + 1/I2)) with T = k twist and the momentum about the axis
// kept; a brake on a wheel hinged to a moving knuckle holds a torque below
// its capacity, slips at exactly (T - C)/I above it and leaves the wheel
// free when released; `brake` and `brake.<name>` inputs; loader errors.
#include <stdio.h>

#include "sidcar/sim.h"
#include "../test.h"

static const double kIs = 0.02, kIw = 1.0, kK = 5000.0; // kg m^2, N m/rad

static scModel *load(const char *xml, scError *err) {
  return sc_model_load_urdf_string(xml, strlen(xml), "shaft.urdf", NULL,
                                   NULL, err);
}

#define INERTIA(iyy)                                                     \
  "<inertial><mass value=\"5\"/><inertia ixx=\"0.5\" ixy=\"0\" ixz=\"0\" " \
  "iyy=\"" #iyy "\" iyz=\"0\" izz=\"0.5\"/></inertial>"

static const char kShaftXml[] =
    "<robot name=\"halfshaft\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"diff_l\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"side_gear_l\"/><axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"side_gear_l\">" INERTIA(0.02) "</link>\n"
    "  <joint name=\"hub_fl\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"wheel_fl\"/><origin xyz=\"0 0.7 0\"/><axis xyz=\"0 1 0\"/>"
    "</joint>\n"
    "  <link name=\"wheel_fl\">" INERTIA(1.0) "</link>\n"
    "  <sidcar:shaft name=\"halfshaft_l\" link1=\"side_gear_l\" "
    "point1=\"0 0.05 0\" link2=\"wheel_fl\" point2=\"0 -0.05 0\" k=\"5000\" "
    "loss=\"0\" omega1=\"2\"/>\n"
    "</robot>\n";

// Every brake.<name> input at `v` (the scenario's `brake`).
static void set_all_brakes(scSim *s, double v) {
  for (int i = 0; i < sc_sim_input_count(s); ++i)
    if (strncmp(sc_sim_input_def(s, i)->name, "brake.", 6) == 0)
      sc_sim_set_input(s, i, v);
}

static scSim *make_sim(const scModel *m) {
  scSimOptions o = sc_sim_default_options();
  o.gravity[2] = 0.0;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static void test_shaft_oscillates(void) {
  scError err = {{0}};
  scModel *m = load(kShaftXml, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m && m->nshaft == 1);
  scSim *s = make_sim(m);
  ENSURE(s);
  int si = sc_sim_shaft_index(s, "halfshaft_l");
  const scOdeShaft *sh = sc_sim_shaft(s, si);
  ENSURE(si == 0 && sh);
  int probes = 0;
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    probes += strcmp(sc_sim_probe_name(s, i), "halfshaft_l.torque[N*m]") == 0;
  ENSURE(probes == 1);
  const double w0 = 10.0;
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "diff_l"), w0, &err));
  double omega = sqrt(kK * (1.0 / kIs + 1.0 / kIw)), dt = 1e-4;
  double peak = 0.0, t_peak = 0.0, worst_t = 0.0, worst_l = 0.0;
  int steps = (int)(0.5 * M_PI / omega / dt) + 200; // past a quarter period
  for (int i = 0; i < steps; ++i) {
    ENSURE(sc_sim_step(s, &err));
    if (-sh->channel.x > peak) {
      peak = -sh->channel.x;
      t_peak = sc_sim_time(s);
    }
    worst_t = fmax(worst_t, fabs(sh->channel.total - kK * sh->channel.x));
  }
  // momentum about y (both hinges on y, the torque along s = +y)
  const scOdeShaft *e = sh;
  double w1 = dBodyGetAngularVel(e->def.body1)[1];
  double w2 = dBodyGetAngularVel(e->def.body2)[1];
  worst_l = fabs(kIs * w1 + kIw * w2 - kIs * w0);
  // a body 1 ahead of body 2 is a negative twist: peak |x| = v_rel / omega
  double want = w0 / omega;
  printf("  omega %.4f rad/s: peak twist %.6f rad at %.5f s (%.6f at "
         "%.5f s); |T - k x| <= %.2g N m; momentum error %.2g N m s; axis "
         "(%g %g %g)\n", omega, peak, t_peak, want, 0.5 * M_PI / omega,
         worst_t, worst_l, e->axis[0], e->axis[1], e->axis[2]);
  ENSURE_REL(peak, want, 2e-3);
  ENSURE_NEAR(t_peak, 0.5 * M_PI / omega, 2.0 * dt);
  ENSURE(worst_t <= 1e-12 * kK * peak);
  ENSURE(worst_l <= 1e-12 * kIs * w0);
  ENSURE_NEAR(e->axis[1], 1.0, 1e-15);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// A wheel with its centre of mass 0.1 m off its hinge, held by a shaft
// from the world against gravity: after sc_sim_settle the shaft carries
// m g r = 4.905 N m at the twist m g r / k.
static void test_shaft_settles(void) {
  static const char xml[] =
      "<robot name=\"held\">\n  <link name=\"world\"/>\n"
      "  <joint name=\"hub\" type=\"continuous\"><parent link=\"world\"/>"
      "<child link=\"wheel\"/><origin xyz=\"0 0.7 0\"/><axis xyz=\"0 1 0\"/>"
      "</joint>\n  <link name=\"wheel\"><inertial><origin xyz=\"0.1 0 0\"/>"
      "<mass value=\"5\"/><inertia ixx=\"0.5\" ixy=\"0\" ixz=\"0\" "
      "iyy=\"1\" iyz=\"0\" izz=\"0.5\"/></inertial></link>\n"
      "  <sidcar:shaft name=\"hs\" link1=\"world\" point1=\"0 0 0\" "
      "link2=\"wheel\" point2=\"0 -0.05 0\" k=\"5000\" loss=\"0.2\" "
      "omega1=\"2\"/>\n</robot>\n";
  scError err = {{0}};
  scModel *m = load(xml, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  ENSURE(sc_sim_settle(s, &err));
  const scOdeShaft *sh = sc_sim_shaft(s, 0);
  double mgr = 5.0 * 9.81 * 0.1, x0 = sh->channel.x;
  double t0 = sh->channel.total;
  for (int i = 0; i < 2000; ++i) ENSURE(sc_sim_step(s, &err));
  printf("  settled: T %.9f N m (m g r %.9f), twist %.9f rad (%.9f), after "
         "0.2 s %.9f rad, dissipated %.2g J\n", t0, mgr, x0, mgr / 5000.0,
         sh->channel.x, sh->dissipated);
  // The settle ends with SID's damping term still holding a little (it
  // arrests a slow creep); the settled state drops it and the wheel moves
  // the last 5e-4 of the twist.
  ENSURE_REL(t0, mgr, 1e-3);
  ENSURE_REL(x0, mgr / 5000.0, 1e-3);
  ENSURE_REL(sh->channel.x, mgr / 5000.0, 1e-4);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static const char kBrakeXml[] =
    "<robot name=\"brake\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"steer_fl\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"knuckle_fl\"/><origin xyz=\"0 0.7 0\"/>"
    "<axis xyz=\"0 0 1\"/></joint>\n"
    "  <link name=\"knuckle_fl\">" INERTIA(0.3) "</link>\n"
    "  <joint name=\"hub_fl\" type=\"continuous\"><parent link=\"knuckle_fl\"/>"
    "<child link=\"wheel_fl\"/><origin xyz=\"0 0.1 0\"/><axis xyz=\"0 1 0\"/>"
    "</joint>\n"
    "  <link name=\"wheel_fl\">" INERTIA(1.0) "</link>\n"
    "  <joint name=\"hub_rl\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"wheel_rl\"/><origin xyz=\"-2.5 0.8 0\"/>"
    "<axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"wheel_rl\">" INERTIA(1.0) "</link>\n"
    "  <sidcar:brake name=\"brake_fl\" joint=\"hub_fl\" torque_max=\"1200\"/>\n"
    "  <sidcar:brake name=\"brake_rl\" joint=\"hub_rl\" torque_max=\"800\"/>\n"
    "</robot>\n";

static void test_brake(void) {
  scError err = {{0}};
  scModel *m = load(kBrakeXml, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m && m->nbrake == 2);
  scSim *s = make_sim(m);
  ENSURE(s);
  int fl = sc_sim_input_id(s, "brake.brake_fl");
  int rl = sc_sim_input_id(s, "brake.brake_rl");
  ENSURE(fl == 0 && rl == 1);
  int wheel = sc_model_link_index(m, "wheel_fl");
  const scClutchState *st = sc_sim_brake_state(s, fl);
  const double dt = 1e-4, I = 1.0;
  // 1. below capacity: 500 N m on the wheel, brake at 1 (C = 1200 N m)
  set_all_brakes(s, 1.0);
  double worst_slip = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double tq[3] = {0, 500.0, 0};
    sc_sim_add_link_torque(s, wheel, tq);
    ENSURE(sc_sim_step(s, &err));
    worst_slip = fmax(worst_slip, fabs(st->slip));
  }
  printf("  500 N m, C = 1200 N m: torque on the wheel %.9f N m, slip <= "
         "%.2g rad/s, locked %g\n", st->torque, worst_slip, st->locked);
  ENSURE(worst_slip < 1e-9);
  ENSURE_NEAR(st->torque, -500.0, 1e-6);
  ENSURE(st->locked == 1.0);
  // 2. above capacity: 2000 N m, brake.brake_fl = 1 (the rear released by
  // `brake` = 0 first: the named input overrides)
  set_all_brakes(s, 0.0);
  sc_sim_set_input(s, fl, 1.0);
  double w_prev = 0.0, worst_acc = 0.0, w = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double tq[3] = {0, 2000.0, 0};
    sc_sim_add_link_torque(s, wheel, tq);
    ENSURE(sc_sim_step(s, &err));
    w = st->w2; // the wheel's rate about the axis (the knuckle's is ~0)
    if (i > 0) worst_acc = fmax(worst_acc, fabs((w - w_prev) / dt - 800.0 / I));
    w_prev = w;
  }
  printf("  2000 N m, C = 1200 N m: slips, torque %.9f N m, rate %.9f rad/s "
         "after 0.1 s (80), |dw/dt - (T - C)/I| <= %.2g rad/s^2\n",
         st->torque, w, worst_acc);
  ENSURE_NEAR(st->torque, -1200.0, 1e-9);
  ENSURE(worst_acc < 1e-6);
  ENSURE(st->locked == 0.0);
  // 3. released: the spinning rear wheel keeps its rate exactly
  const scClutchState *rs = sc_sim_brake_state(s, rl);
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "hub_rl"), 50.0, &err));
  for (int i = 0; i < 100; ++i) ENSURE(sc_sim_step(s, &err));
  printf("  released: rear wheel %.15f rad/s (50), torque %g\n", rs->w2,
         rs->torque);
  ENSURE(rs->w2 == 50.0 && rs->torque == 0.0 && rs->capacity == 0.0);
  // ... and braked at 0.5 (C = 400 N m) from the world: -C/I exactly
  sc_sim_set_input(s, rl, 0.5);
  for (int i = 0; i < 1000; ++i) ENSURE(sc_sim_step(s, &err));
  printf("  rear at 0.5: %.12f rad/s after 0.1 s (%.12f)\n", rs->w2,
         50.0 - 400.0 * 0.1 / I);
  ENSURE_NEAR(rs->w2, 50.0 - 400.0 * 0.1 / I, 1e-9);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void expect_error(const char *body, const char *fragment) {
  char xml[4096];
  snprintf(xml, sizeof xml,
           "<robot name=\"bad\">\n  <link name=\"world\"/>\n"
           "  <joint name=\"j1\" type=\"continuous\"><parent link=\"world\"/>"
           "<child link=\"a\"/><axis xyz=\"0 1 0\"/></joint>\n"
           "  <link name=\"a\">" INERTIA(0.1) "</link>\n"
           "  <joint name=\"j2\" type=\"continuous\"><parent link=\"world\"/>"
           "<child link=\"b\"/><origin xyz=\"0 1 0\"/><axis xyz=\"0 1 0\"/>"
           "</joint>\n  <link name=\"b\">" INERTIA(0.1) "</link>\n"
           "  <joint name=\"fix\" type=\"fixed\"><parent link=\"b\"/>"
           "<child link=\"c\"/></joint>\n  <link name=\"c\"/>\n"
           "  %s\n</robot>\n", body);
  scError err = {{0}};
  scModel *m = load(xml, &err);
  if (m || !strstr(err.message, fragment) ||
      !strstr(err.message, "shaft.urdf:9: "))
    fprintf(stderr, "  for %s\n  got '%s'\n  want '%s'\n", body, err.message,
            fragment);
  ENSURE(!m);
  ENSURE(strstr(err.message, fragment));
  ENSURE(strstr(err.message, "shaft.urdf:9: "));
}

static void test_loader_errors(void) {
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 0 0\" "
               "link2=\"b\" k=\"1\" loss=\"0\" omega1=\"1\"/>",
               "missing attribute 'point2'");
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 0\" "
               "link2=\"b\" point2=\"0 0 0\" k=\"1\" loss=\"0\" omega1=\"1\"/>",
               "'point1'");
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 0 0\" "
               "link2=\"a\" point2=\"0 1 0\" k=\"1\" loss=\"0\" omega1=\"1\"/>",
               "are the same link");
  expect_error("<sidcar:shaft name=\"s\" link1=\"b\" point1=\"0 0 0\" "
               "link2=\"c\" point2=\"0 1 0\" k=\"1\" loss=\"0\" omega1=\"1\"/>",
               "one rigid body");
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 1 0\" "
               "link2=\"b\" point2=\"0 0 0\" k=\"1\" loss=\"0\" omega1=\"1\"/>",
               "coincide");
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 0 0\" "
               "link2=\"b\" point2=\"0 0 0\" loss=\"0\" omega1=\"1\"/>",
               "missing attribute 'k'");
  expect_error("<sidcar:shaft name=\"s\" link1=\"a\" point1=\"0 0 0\" "
               "link2=\"b\" point2=\"0 0 0\" k=\"1\" loss=\"-1\" "
               "omega1=\"1\"/>", "'loss' must be >= 0");
  expect_error("<sidcar:brake name=\"br\" joint=\"j1\"/>",
               "missing attribute 'torque_max'");
  expect_error("<sidcar:brake name=\"br\" joint=\"j1\" torque_max=\"-5\"/>",
               "'torque_max' must be >= 0");
  expect_error("<sidcar:brake name=\"br\" joint=\"fix\" torque_max=\"5\"/>",
               "it must be revolute or continuous");
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_shaft_oscillates, filter);
  RUN_TEST(test_shaft_settles, filter);
  RUN_TEST(test_brake, filter);
  RUN_TEST(test_loader_errors, filter);
  TEST_MAIN_END();
}
