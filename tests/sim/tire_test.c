// sidcar:tire in a simulation: a wheel under a mass settles on the ground
// with the load = the weight; a free wheel rolls down a 20% slope with
// a = g sin(theta) M / (M + I / rho^2); the loader's checks.
#include <stdio.h>

#include "sidcar/sim.h"
#include "../test.h"

static const char *const kTire =
    "  <sidcar:tire name=\"tire\" joint=\"axle\" radius=\"0.3\" kz=\"2e5\" "
    "cz=\"%g\" rolling=\"%g\" damping_x=\"%g\"/>\n";

// Quarter car: a chassis on a vertical slider, the wheel hinged to it;
// `world` is what the world link holds (collision shapes: a road).
static scModel *quarter_car_on(double mc, double mw, double iw,
                               const char *world) {
  static char xml[4096];
  char tire[512];
  snprintf(tire, sizeof tire, kTire, 3000.0, 0.01, 1000.0);
  snprintf(xml, sizeof xml,
    "<robot name=\"quarter\">\n"
    "  <link name=\"world\">%s</link>\n"
    "  <joint name=\"lift\" type=\"prismatic\"><parent link=\"world\"/>"
    "<child link=\"chassis\"/><origin xyz=\"0 0 0.3\"/><axis xyz=\"0 0 1\"/>"
    "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"chassis\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"axle\" type=\"continuous\"><parent link=\"chassis\"/>"
    "<child link=\"wheel\"/><axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"wheel\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n%s"
    "</robot>\n", world, mc, mw, iw / 2, iw, iw / 2, tire);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "quarter.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

static scModel *quarter_car(double mc, double mw, double iw) {
  return quarter_car_on(mc, mw, iw, "");
}

static void test_settles_with_load_equal_weight(void) {
  const double mc = 300.0, mw = 15.0;
  scModel *m = quarter_car(mc, mw, 0.6);
  ENSURE(m);
  ENSURE(m->ntire == 1);
  scSimOptions o = sc_sim_default_options();
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  ENSURE(sc_sim_settle(s, &err));
  for (int i = 0; i < 1000; ++i) ENSURE(sc_sim_step(s, &err));
  const scTireState *st = sc_sim_tire_state(s, sc_sim_tire_index(s, "tire"));
  ENSURE(st);
  double w = (mc + mw) * 9.81;
  printf("  load %.4f N, weight %.4f N (%+.4f%%), penetration %.6f m "
         "(W / kz = %.6f)\n", st->load, w, 100.0 * (st->load / w - 1.0),
         st->penetration, w / 2e5);
  ENSURE_REL(st->load, w, 0.005);
  // The probes are recorded.
  bool found = false;
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), "tire.load[N]") == 0)
      found = *sc_sim_probe_source(s, i) == st->load;
  ENSURE(found);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// A wheel on a chassis that moves in the slope's plane (two sliders: along
// the slope and along its normal) on a road rising towards +x.
static scModel *slope_car(double theta, double mcar, double mc, double mw,
                          double iw, double pen) {
  static char xml[6144];
  char tire[512];
  snprintf(tire, sizeof tire, kTire, 5000.0, 0.0, 2000.0);
  double c = cos(theta), sn = sin(theta), h = 0.3 - pen;
  snprintf(xml, sizeof xml,
    "<robot name=\"slope\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"along\" type=\"prismatic\"><parent link=\"world\"/>"
    "<child link=\"carriage\"/><axis xyz=\"%.17g 0 %.17g\"/>"
    "<limit lower=\"-100\" upper=\"100\" effort=\"0\" velocity=\"0\"/>"
    "</joint>\n"
    "  <link name=\"carriage\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"normal\" type=\"prismatic\"><parent link=\"carriage\"/>"
    "<child link=\"chassis\"/><origin xyz=\"%.17g 0 %.17g\"/>"
    "<axis xyz=\"%.17g 0 %.17g\"/>"
    "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"chassis\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"axle\" type=\"continuous\"><parent link=\"chassis\"/>"
    "<child link=\"wheel\"/><axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"wheel\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n%s"
    "</robot>\n", c, sn, mcar, -sn * h, c * h, -sn, c, mc, mw, iw / 2, iw,
    iw / 2, tire);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "slope.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

static void test_rolls_down_a_20_percent_slope(void) {
  const double theta = atan(0.2), g = 9.81;
  const double mcar = 1.0, mc = 100.0, mw = 10.0, iw = 0.5;
  double pen = (mc + mw) * g * cos(theta) / 2e5; // static radial deflection
  scModel *m = slope_car(theta, mcar, mc, mw, iw, pen);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  o.slope_rad = theta;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  const double dir[3] = {cos(theta), 0.0, sin(theta)}; // up the slope
  int body = m->link[sc_model_link_index(m, "chassis")].body;
  double v1 = 0.0, v3 = 0.0, kmax = 0.0, load = 0.0;
  const scTireState *st = sc_sim_tire_state(s, 0);
  for (int i = 1; i <= 30000; ++i) {
    ENSURE(sc_sim_step(s, &err));
    double vel[3];
    sc_sim_body_motion(s, body, NULL, vel, NULL);
    double v = vel[0] * dir[0] + vel[2] * dir[2];
    if (i == 10000) v1 = v;
    if (i == 30000) v3 = v;
    if (i > 10000) {
      kmax = fmax(kmax, fabs(st->kappa));
      load = st->load;
    }
  }
  double a = (v3 - v1) / 2.0; // [m/s^2], from t = 1 s to 3 s
  double mtot = mcar + mc + mw, rho = 0.3 - pen;
  double want = -g * sin(theta) * mtot / (mtot + iw / (rho * rho));
  printf("  a %.5f m/s^2, g sin(theta) M / (M + I / rho^2) = %.5f "
         "(%+.3f%%); speed at 3 s %.3f m/s; |slip| <= %.2g; load %.2f N "
         "(%.2f)\n", a, want, 100.0 * (a / want - 1.0), v3, kmax, load,
         (mc + mw) * g * cos(theta));
  ENSURE_REL(a, want, 0.02);
  ENSURE(kmax < 0.02); // far below the peak: the tire rolls, no sliding
  sc_sim_destroy(s);
  sc_model_free(m);
}

// A braked or driven wheel on a test trailer: a carriage driven along x at
// V (sidcar:drive), the chassis on a vertical slider under it, the wheel
// hinged to the chassis, a constant torque T about the axle (+y: driving
// towards +x). In steady state Fx rho = T and the slip is where the law's
// curve gives that Fx.
static void driven_wheel(double torque, double *fx, double *law, double *kappa) {
  static char xml[4096];
  char tire[512];
  snprintf(tire, sizeof tire, kTire, 3000.0, 0.0, 1000.0);
  snprintf(xml, sizeof xml,
    "<robot name=\"trailer\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"tow\" type=\"prismatic\"><parent link=\"world\"/>"
    "<child link=\"carriage\"/><axis xyz=\"1 0 0\"/>"
    "<limit lower=\"-1e3\" upper=\"1e3\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"carriage\"><inertial><mass value=\"10\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <sidcar:drive joint=\"tow\"/>\n"
    "  <joint name=\"lift\" type=\"prismatic\"><parent link=\"carriage\"/>"
    "<child link=\"chassis\"/><origin xyz=\"0 0 0.3\"/><axis xyz=\"0 0 1\"/>"
    "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"chassis\"><inertial><mass value=\"400\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"axle\" type=\"continuous\"><parent link=\"chassis\"/>"
    "<child link=\"wheel\"/><axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"wheel\"><inertial><mass value=\"15\"/><inertia "
    "ixx=\"0.4\" ixy=\"0\" ixz=\"0\" iyy=\"0.8\" iyz=\"0\" izz=\"0.4\"/>"
    "</inertial></link>\n%s"
    "</robot>\n", tire);
  *fx = *law = *kappa = NAN;
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "trailer.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  ENSURE(sc_sim_settle(s, &err));
  const double V = 10.0;
  int drive = sc_sim_input_id(s, "drive.tow");
  ENSURE(drive >= 0);
  int wl = sc_model_link_index(m, "wheel");
  // The wheel starts at rest and the tire spins it up in the first 0.5 s;
  // then the torque comes on.
  const scTireState *st = sc_sim_tire_state(s, 0);
  for (int i = 1; i <= 20000; ++i) { // 2 s; sigma / V = 0.03 s
    double t = i * o.dt;
    sc_sim_set_input(s, drive, V * t);
    sc_sim_set_input(s, drive + 1, V);
    double tq[3] = {0, i > 5000 ? torque : 0.0, 0};
    sc_sim_add_link_torque(s, wl, tq);
    ENSURE(sc_sim_step(s, &err));
  }
  double rho = 0.3 - st->penetration;
  *fx = st->fx;
  // The slip from the wheel's and the carriage's motion, not the lagged one.
  *kappa = st->kappa_kin;
  *law = sc_tire_fx(&m->tire[0].params, st->kappa_kin, st->load);
  printf("  T %+6.1f N m: Fx %9.3f N, T / rho %9.3f N, law at kinematic "
         "slip %+.6f (lagged %+.6f) and load %.1f N: %9.3f N\n", torque, st->fx, torque / rho,
         st->kappa_kin, st->kappa, st->load, *law);
  ENSURE_REL(st->fx * rho, torque, 2e-3);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_braked_and_driven_wheel(void) {
  static const double torques[] = {-900.0, -300.0, 300.0, 900.0};
  for (int i = 0; i < 4; ++i) {
    double fx = 0, law = 0, kappa = 0;
    driven_wheel(torques[i], &fx, &law, &kappa);
    ENSURE(isfinite(fx));
    ENSURE_NEAR(fx, law, 1e-3 * fabs(law) + 1e-6);
    ENSURE(torques[i] > 0 ? kappa > 0 : kappa < 0);
  }
}

static void test_loader_errors(void) {
  static const char *const bad[] = {
      "<sidcar:tire joint=\"axle\"/>", // no radius
      "<sidcar:tire joint=\"axle\" radius=\"-1\"/>",
      "<sidcar:tire joint=\"axle\" radius=\"0.3\" kz=\"0\"/>",
      "<sidcar:tire joint=\"nope\" radius=\"0.3\"/>",
      "<sidcar:tire joint=\"axle\" radius=\"0.3\" colour=\"red\"/>",
      "<sidcar:tire joint=\"axle\" radius=\"0.3\"/>"
      "<sidcar:tire joint=\"axle\" radius=\"0.3\"/>",
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    char xml[2048];
    snprintf(xml, sizeof xml,
      "<robot name=\"w\"><link name=\"world\"/>"
      "<joint name=\"lift\" type=\"prismatic\"><parent link=\"world\"/>"
      "<child link=\"c\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" "
      "upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>"
      "<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
      "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<joint name=\"axle\" type=\"continuous\"><parent link=\"c\"/>"
      "<child link=\"w\"/><axis xyz=\"0 1 0\"/></joint>"
      "<link name=\"w\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
      "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "%s</robot>", bad[i]);
    scError err = {{0}};
    scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "w.urdf", NULL,
                                           NULL, &err);
    printf("  %s\n", err.message);
    ENSURE(!m);
    ENSURE(strstr(err.message, "w.urdf:") && strstr(err.message, "tire"));
  }
}

// The road through ODE's collision: a world collision box (a 50 mm block
// on the road) under the quarter car's wheel carries it, and the wheel
// centre settles at the box top + r - W / kz; with the box 2 m away the
// ground plane carries it at r - W / kz.
static void stand_near_box(double box_x, double want_top) {
  const double mc = 300.0, mw = 15.0, top = 0.05, kz = 2e5, r = 0.3;
  char box[256];
  snprintf(box, sizeof box, "<collision><origin xyz=\"%g 0 %g\"/><geometry>"
           "<box size=\"1 1 %g\"/></geometry></collision>", box_x, top / 2,
           top);
  scModel *m = quarter_car_on(mc, mw, 0.6, box);
  ENSURE(m);
  scError err = {{0}};
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  ENSURE(sc_sim_settle(s, &err));
  const scTireState *st = sc_sim_tire_state(s, 0);
  scPose p = sc_sim_link_pose(s, sc_model_link_index(m, "wheel"));
  double w = (mc + mw) * 9.81, want = want_top + r - w / kz;
  printf("  box at x = %g m: load %.4f N (weight %.4f), wheel centre %.7f m "
         "(road + r - W / kz = %.7f)\n", box_x, st->load, w, p.p[2], want);
  ENSURE_REL(st->load, w, 1e-6);
  ENSURE(p.p[2] - want < 1e-6 && want - p.p[2] < 1e-6);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_road_through_collision(void) {
  stand_near_box(0.0, 0.05);
  stand_near_box(2.0, 0.0);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_settles_with_load_equal_weight, filter);
  RUN_TEST(test_rolls_down_a_20_percent_slope, filter);
  RUN_TEST(test_braked_and_driven_wheel, filter);
  RUN_TEST(test_road_through_collision, filter);
  RUN_TEST(test_loader_errors, filter);
  TEST_MAIN_END();
}
