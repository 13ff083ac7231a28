// sidcar:gear on ODE's transmission joint: the speed ratio, the torque
// ratio (virtual work: T2 = -T1 / ratio at rest) and the backlash's free
// play, on two gears with parallel axes 0.1 m apart.
#include <stdio.h>

#include "sidcar/pose.h"
#include "sidcar/sim.h"
#include "../test.h"

static const double kRatio = -0.5; // gear b turns half as fast, opposite

// Two gears on the world; gear b optionally held by a SID spring.
static scModel *gears(double backlash, bool spring, double ja, double jb) {
  static char xml[4096];
  snprintf(xml, sizeof xml,
    "<robot name=\"gears\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"a\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"ga\"/><axis xyz=\"0 0 1\"/>"
    "<dynamics damping=\"%g\"/></joint>\n"
    "  <link name=\"ga\"><inertial><mass value=\"1\"/><inertia ixx=\"%g\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/></inertial></link>\n"
    "  <joint name=\"b\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"gb\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>"
    "<dynamics damping=\"%g\"/></joint>\n"
    "  <link name=\"gb\"><inertial><mass value=\"1\"/><inertia ixx=\"%g\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/></inertial></link>\n"
    "  <sidcar:gear name=\"mesh\" joint1=\"a\" joint2=\"b\" ratio=\"%g\" "
    "backlash=\"%g\"/>\n"
    "  %s\n"
    "</robot>\n",
    spring ? 0.05 : 0.0, ja, ja, ja, spring ? 0.05 : 0.0, jb, jb, jb, kRatio,
    backlash,
    spring ? "<sidcar:sid joint=\"b\" k=\"100\" loss=\"0\" omega1=\"1\"/>"
           : "");
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "gears.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

// Rotation of a link about z [rad], continued from `prev`.
static double angle_z(const scSim *s, int link, double prev) {
  scPose p = sc_sim_link_pose(s, link);
  double a = 2.0 * atan2(p.q[3], p.q[0]);
  a -= 2.0 * M_PI * floor((a - prev + M_PI) / (2.0 * M_PI));
  return a;
}

static void torque_z(scSim *s, int link, double t) {
  double tq[3] = {0, 0, t};
  sc_sim_add_link_torque(s, link, tq);
}

static void test_speed_and_torque_ratio(void) {
  scModel *m = gears(0.0, true, 0.01, 0.04);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  o.gravity[2] = 0.0;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  int la = sc_model_link_index(m, "ga"), lb = sc_model_link_index(m, "gb");
  const double t1 = 2.0; // [N m] on gear a
  double aa = 0.0, ab = 0.0, worst = 0.0;
  for (int i = 0; i < 100000; ++i) { // 10 s: the hinges' damping settles it
    torque_z(s, la, t1);
    ENSURE(sc_sim_step(s, &err));
    aa = angle_z(s, la, aa);
    ab = angle_z(s, lb, ab);
    if (fabs(aa) > 1e-3) worst = fmax(worst, fabs(ab / aa - kRatio));
  }
  const scChannel *spring = sc_force_registry_channel(sc_sim_forces(s), 0, 0);
  const double *mesh = NULL; // the recorded mesh torque on b
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), "mesh.torque[N*m]") == 0)
      mesh = sc_sim_probe_source(s, i);
  ENSURE(mesh);
  printf("  angles a %.6f, b %.6f rad: b/a - ratio worst %.2g; spring "
         "torque on b %.6f N m for -T1/ratio = %.6f; recorded mesh torque "
         "on b %.6f N m for T1/ratio = %.6f\n", aa, ab, worst,
         -spring->total, -t1 / kRatio, *mesh, t1 / kRatio);
  ENSURE(worst < 1e-6);
  // The spring holds gear b with -T1/ratio: its torque on b is -total.
  ENSURE_REL(-spring->total, -t1 / kRatio, 1e-4);
  // The mesh holds b against the spring: T1 / ratio (virtual work), to
  // the same settling as the spring.
  ENSURE_REL(*mesh, t1 / kRatio, 1e-4);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// Gear a is heavy (it hardly moves), gear b light and pushed each way by a
// small torque: b's position relative to the mesh spans the backlash.
static void test_backlash_free_play(void) {
  const double play = 0.02; // [rad] at joint 2 (gear b)
  for (int with = 0; with < 2; ++with) {
    scModel *m = gears(with ? play : 0.0, false, 100.0, 1e-3);
    ENSURE(m);
    scSimOptions o = sc_sim_default_options();
    o.gravity[2] = 0.0;
    scError err = {{0}};
    scSim *s = sc_sim_create(m, &o, &err);
    ENSURE(s);
    int la = sc_model_link_index(m, "ga"), lb = sc_model_link_index(m, "gb");
    double aa = 0.0, ab = 0.0, lo = 0.0, hi = 0.0;
    for (int i = 0; i < 20000; ++i) { // 1 s each way
      torque_z(s, lb, i < 10000 ? 1e-3 : -1e-3);
      ENSURE(sc_sim_step(s, &err));
      aa = angle_z(s, la, aa);
      ab = angle_z(s, lb, ab);
      double rel = ab - kRatio * aa;
      lo = fmin(lo, rel);
      hi = fmax(hi, rel);
    }
    printf("  backlash %g rad: gear b moved from %.6f to %.6f rad against "
           "the mesh (play %.6f)\n", with ? play : 0.0, lo, hi, hi - lo);
    if (with) {
      ENSURE_REL(hi - lo, play, 0.02);
      ENSURE_NEAR(hi, 0.5 * play, 0.02 * play); // it starts in the middle
    } else {
      ENSURE(hi - lo < 1e-6);
    }
    sc_sim_destroy(s);
    sc_model_free(m);
  }
}

// What ODE's one parallel-axes mesh cannot do is refused with the reason.
static void test_refusals(void) {
  scModel *m = gears(0.0, false, 0.01, 0.01);
  ENSURE(m);
  m->gear[0].ratio = 0.5; // a positive ratio needs two meshes
  scSimOptions o = sc_sim_default_options();
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(!s);
  ENSURE(strstr(err.message, "same way"));
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_speed_and_torque_ratio, filter);
  RUN_TEST(test_backlash_free_play, filter);
  RUN_TEST(test_refusals, filter);
  TEST_MAIN_END();
}
