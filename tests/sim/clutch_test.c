// sidcar:clutch: two flywheels on a common axis reach a common speed in
// t = I1 I2 dw / (C (I1 + I2)) with angular momentum conserved and the
// friction work equal to the kinetic-energy loss; a locked clutch passes a
// torque below its capacity and slips above it; the loader's checks.
#include <stdio.h>

#include "sidcar/sim.h"
#include "../test.h"

static const double kI1 = 0.2, kI2 = 0.05; // [kg m^2]
// Capacity: 2 surfaces x mu 0.4 x 625 N x 0.1 m = 50 N m.
static const double kCap = 50.0;

static scModel *two_flywheels(void) {
  static char xml[4096];
  snprintf(xml, sizeof xml,
    "<robot name=\"clutch\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"crank\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"flywheel\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "  <link name=\"flywheel\"><inertial><mass value=\"5\"/><inertia "
    "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n"
    "  <joint name=\"input\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"disc\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0 0 1\"/>"
    "</joint>\n"
    "  <link name=\"disc\"><inertial><mass value=\"2\"/><inertia "
    "ixx=\"0.03\" ixy=\"0\" ixz=\"0\" iyy=\"0.03\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n"
    "  <sidcar:clutch name=\"clutch\" joint1=\"crank\" joint2=\"input\" "
    "mu=\"0.4\" clamp_force=\"625\" radius=\"0.1\" surfaces=\"2\"/>\n"
    "</robot>\n", kI1, kI2);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "clutch.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

static scSim *make_sim(const scModel *m) {
  scSimOptions o = sc_sim_default_options();
  o.gravity[2] = 0.0;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static void lockup(double engagement) {
  scModel *m = two_flywheels();
  ENSURE(m && m->nclutch == 1);
  scSim *s = make_sim(m);
  ENSURE(s);
  scError err = {{0}};
  const double w0 = 100.0;
  int ci = sc_sim_input_id(s, "clutch.clutch");
  ENSURE(ci == 0);
  sc_sim_set_input(s, ci, 0.0); // released: the spin stays on the flywheel
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "crank"), w0, &err));
  sc_sim_set_input(s, ci, engagement);
  const scClutchState *st = sc_sim_clutch_state(s, ci);
  double cap = kCap * engagement;
  double t_lock = -1.0, worst_slip_torque = 0.0;
  for (int i = 0; i < 5000; ++i) {
    ENSURE(sc_sim_step(s, &err));
    if (t_lock < 0.0 && st->locked > 0.5) t_lock = sc_sim_time(s);
    if (t_lock < 0.0)
      worst_slip_torque = fmax(worst_slip_torque, fabs(st->torque - cap));
  }
  double want_t = kI1 * kI2 * w0 / (cap * (kI1 + kI2));
  double want_w = kI1 * w0 / (kI1 + kI2);
  double l0 = kI1 * w0, l1 = kI1 * st->w1 + kI2 * st->w2;
  double e0 = 0.5 * kI1 * w0 * w0;
  double e1 = 0.5 * kI1 * st->w1 * st->w1 + 0.5 * kI2 * st->w2 * st->w2;
  printf("  engagement %.2f (C = %.1f N m): locked at %.5f s for %.5f s "
         "(%+.3f%%); common speed %.9f / %.9f rad/s; momentum error %.2g; "
         "friction work %.6f J, KE loss %.6f J (rel diff %.2g); torque while "
         "slipping - C: worst %.2g N m\n", engagement, cap, t_lock, want_t,
         100.0 * (t_lock / want_t - 1.0), st->w1, st->w2,
         fabs(l1 / l0 - 1.0), st->dissipated, e0 - e1,
         fabs(st->dissipated / (e0 - e1) - 1.0), worst_slip_torque);
  ENSURE_REL(t_lock, want_t, 0.02);
  ENSURE_REL(st->w1, want_w, 1e-6);
  ENSURE_REL(st->w2, want_w, 1e-6);
  ENSURE(fabs(l1 / l0 - 1.0) < 1e-6);
  ENSURE_REL(st->dissipated, e0 - e1, 1e-6);
  ENSURE(worst_slip_torque < 1e-6 * cap);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_lockup_full(void) { lockup(1.0); }
static void test_lockup_half_pedal(void) { lockup(0.5); }

// From rest, locked; a torque T on the flywheel for 0.2 s.
static void hold(double t_ext, bool *locked, double *torque, double *slip) {
  *locked = false;
  scModel *m = two_flywheels();
  ENSURE(m);
  scSim *s = make_sim(m);
  ENSURE(s);
  scError err = {{0}};
  int lf = sc_model_link_index(m, "flywheel");
  const scClutchState *st = sc_sim_clutch_state(s, 0);
  bool always = true;
  for (int i = 0; i < 2000; ++i) {
    double tq[3] = {0, 0, t_ext};
    sc_sim_add_link_torque(s, lf, tq);
    ENSURE(sc_sim_step(s, &err));
    always = always && st->locked > 0.5;
  }
  *locked = always;
  *torque = st->torque;
  *slip = st->slip;
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_locked_below_capacity_slips_above(void) {
  bool locked = false;
  double torque = 0.0, slip = 0.0;
  // Needed on the disc: T I2 / (I1 + I2) = 20 N m < 50.
  hold(100.0, &locked, &torque, &slip);
  printf("  T 100 N m: locked %d, torque %.9f N m (T I2 / (I1+I2) = %.9f), "
         "slip %.2g rad/s\n", locked, torque, 100.0 * kI2 / (kI1 + kI2),
         slip);
  ENSURE(locked);
  ENSURE_REL(torque, 100.0 * kI2 / (kI1 + kI2), 1e-6);
  // Needed 80 N m > 50: it slips at the capacity, the slip growing at
  // (T - C) / I1 - C / I2 = 750 rad/s^2.
  hold(400.0, &locked, &torque, &slip);
  double want = ((400.0 - kCap) / kI1 - kCap / kI2) * 0.2;
  printf("  T 400 N m: locked %d, torque %.9f N m (C = %.1f), slip after "
         "0.2 s %.6f rad/s (%.6f)\n", locked, torque, kCap, slip, want);
  ENSURE(!locked);
  ENSURE_REL(torque, kCap, 1e-9);
  ENSURE_REL(slip, want, 1e-3);
}

static void test_released_transmits_nothing(void) {
  scModel *m = two_flywheels();
  ENSURE(m);
  scSim *s = make_sim(m);
  ENSURE(s);
  scError err = {{0}};
  sc_sim_set_input(s, sc_sim_input_id(s, "clutch.clutch"), 0.0);
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "crank"), 50.0, &err));
  for (int i = 0; i < 1000; ++i) ENSURE(sc_sim_step(s, &err));
  const scClutchState *st = sc_sim_clutch_state(s, 0);
  ENSURE(st->torque == 0.0 && st->capacity == 0.0);
  ENSURE_NEAR(st->w1, 50.0, 1e-9);
  ENSURE_NEAR(st->w2, 0.0, 1e-9);
  // Probes.
  int found = 0;
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    found += strncmp(sc_sim_probe_name(s, i), "clutch.", 7) == 0;
  ENSURE(found == 5);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// The tire and the clutch together: a flywheel at 150 rad/s and a wheel
// on one chassis that moves along x (on a carriage) and z; the clutch
// engages over 0.2 s, slips, locks, and the car then rolls at the
// flywheel's rate times the loaded radius.
static void test_pull_away_with_tire(void) {
  static const char xml[] =
    "<robot name=\"pull\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"road\" type=\"prismatic\"><parent link=\"world\"/>"
    "<child link=\"carriage\"/><axis xyz=\"1 0 0\"/>"
    "<limit lower=\"-1e3\" upper=\"1e3\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"carriage\"><inertial><mass value=\"1\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"lift\" type=\"prismatic\"><parent link=\"carriage\"/>"
    "<child link=\"chassis\"/><origin xyz=\"0 0 0.2977\"/><axis xyz=\"0 0 1\"/>"
    "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>\n"
    "  <link name=\"chassis\"><inertial><mass value=\"400\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"crank\" type=\"continuous\"><parent link=\"chassis\"/>"
    "<child link=\"flywheel\"/><origin xyz=\"0.5 0 0\"/><axis xyz=\"0 1 0\"/>"
    "</joint>\n"
    "  <link name=\"flywheel\"><inertial><mass value=\"10\"/><inertia "
    "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"1\"/>"
    "</inertial></link>\n"
    "  <joint name=\"hub\" type=\"continuous\"><parent link=\"chassis\"/>"
    "<child link=\"wheel\"/><axis xyz=\"0 1 0\"/></joint>\n"
    "  <link name=\"wheel\"><inertial><mass value=\"15\"/><inertia "
    "ixx=\"0.4\" ixy=\"0\" ixz=\"0\" iyy=\"0.8\" iyz=\"0\" izz=\"0.4\"/>"
    "</inertial></link>\n"
    "  <sidcar:tire name=\"tire\" joint=\"hub\" radius=\"0.3\" cz=\"3000\" "
    "damping_x=\"1000\"/>\n"
    "  <sidcar:clutch name=\"clutch\" joint1=\"crank\" joint2=\"hub\" "
    "mu=\"0.3\" clamp_force=\"6000\" radius=\"0.1\"/>\n"
    "</robot>\n";
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "pull.urdf", NULL,
                                         NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  sc_sim_set_input(s, sc_sim_input_id(s, "clutch.clutch"), 0.0);
  ENSURE(sc_sim_settle(s, &err));
  // Spin the flywheel (its hinge is on the chassis, which is at rest).
  const scClutchState *cs = sc_sim_clutch_state(s, 0);
  const scTireState *ts = sc_sim_tire_state(s, 0);
  double t_lock = -1.0;
  for (int i = 0; i < 20000; ++i) { // 2 s
    double t = i * o.dt;
    if (i == 0) {
      double tq[3] = {0, 2.0 * 150.0 / o.dt, 0}; // one step: I w / dt
      sc_sim_add_link_torque(s, sc_model_link_index(m, "flywheel"), tq);
    }
    sc_sim_set_input(s, sc_sim_input_id(s, "clutch.clutch"),
                     t < 0.1 ? 0.0 : fmin(1.0, (t - 0.1) / 0.2));
    ENSURE(sc_sim_step(s, &err));
    if (t_lock < 0.0 && t > 0.1 && cs->locked > 0.5) t_lock = sc_sim_time(s);
  }
  double v[3];
  sc_sim_body_motion(s, m->link[sc_model_link_index(m, "chassis")].body,
                     NULL, v, NULL);
  double rho = 0.3 - ts->penetration;
  printf("  locked at %.4f s; at 2 s: flywheel %.4f, wheel %.4f rad/s, car "
         "%.5f m/s for w rho = %.5f (%+.3f%%), slip %.2g, friction work "
         "%.2f J\n", t_lock, cs->w1, cs->w2, v[0], cs->w2 * rho,
         100.0 * (v[0] / (cs->w2 * rho) - 1.0), ts->kappa, cs->dissipated);
  ENSURE(t_lock > 0.1 && t_lock < 2.0);
  ENSURE(cs->locked > 0.5);
  ENSURE_REL(v[0], cs->w2 * rho, 0.01);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// sc_sim_spin passes the start rate across an engaged clutch: both turn
// together and it stays locked.
static void test_spin_across_engaged_clutch(void) {
  scModel *m = two_flywheels();
  ENSURE(m);
  scSim *s = make_sim(m);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "crank"), 70.0, &err));
  const scClutchState *st = sc_sim_clutch_state(s, 0);
  ENSURE(st->locked > 0.5);
  for (int i = 0; i < 1000; ++i) ENSURE(sc_sim_step(s, &err));
  ENSURE_NEAR(st->w1, 70.0, 1e-9);
  ENSURE_NEAR(st->w2, 70.0, 1e-9);
  ENSURE(st->locked > 0.5 && st->dissipated < 1e-9);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_loader_errors(void) {
  static const char *const bad[] = {
      "joint1=\"crank\" joint2=\"input\" mu=\"0.4\" clamp_force=\"1\"",
      "joint1=\"crank\" joint2=\"input\" mu=\"-1\" clamp_force=\"1\" "
      "radius=\"0.1\"",
      "joint1=\"crank\" joint2=\"crank\" mu=\"0.4\" clamp_force=\"1\" "
      "radius=\"0.1\"",
      "joint1=\"crank\" joint2=\"tilted\" mu=\"0.4\" clamp_force=\"1\" "
      "radius=\"0.1\"",
      "joint1=\"crank\" joint2=\"input\" mu=\"0.4\" clamp_force=\"1\" "
      "radius=\"0.1\" surfaces=\"1.5\"",
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    char xml[4096];
    snprintf(xml, sizeof xml,
      "<robot name=\"c\"><link name=\"world\"/>"
      "<joint name=\"crank\" type=\"continuous\"><parent link=\"world\"/>"
      "<child link=\"f\"/><axis xyz=\"0 0 1\"/></joint>"
      "<link name=\"f\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
      "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<joint name=\"input\" type=\"continuous\"><parent link=\"world\"/>"
      "<child link=\"d\"/><axis xyz=\"0 0 1\"/></joint>"
      "<link name=\"d\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
      "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<joint name=\"tilted\" type=\"continuous\"><parent link=\"world\"/>"
      "<child link=\"t\"/><axis xyz=\"1 0 0\"/></joint>"
      "<link name=\"t\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
      "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<sidcar:clutch name=\"k\" %s/></robot>", bad[i]);
    scError err = {{0}};
    scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "c.urdf", NULL,
                                           NULL, &err);
    printf("  %s\n", err.message);
    ENSURE(!m);
    ENSURE(strstr(err.message, "c.urdf:") && strstr(err.message, "clutch"));
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_lockup_full, filter);
  RUN_TEST(test_lockup_half_pedal, filter);
  RUN_TEST(test_locked_below_capacity_slips_above, filter);
  RUN_TEST(test_released_transmits_nothing, filter);
  RUN_TEST(test_pull_away_with_tire, filter);
  RUN_TEST(test_spin_across_engaged_clutch, filter);
  RUN_TEST(test_loader_errors, filter);
  TEST_MAIN_END();
}
