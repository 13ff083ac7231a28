// The run input offset.<sid>: moving a sidcar:sid's zero position during a
// run. A 1 kg mass on a vertical slider hangs on a SID spring (k = 1e4 N/m,
// 16 Hz, with 20 N s/m of joint damping); the offset ramps by 10 mm over
// 1 s and holds: the mass follows statically, at offset - m g / k, within
// the ramp's lag c u / k plus the SID loss, and ends at the new equilibrium.
#include <stdio.h>

#include "sidcar/sim.h"
#include "../test.h"

static const char *kXml =
    "<robot name=\"hang\">\n"
    "  <link name=\"world\"/>\n"
    "  <link name=\"mass\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n"
    "  <joint name=\"lift\" type=\"prismatic\"><parent link=\"world\"/><child "
    "link=\"mass\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" "
    "effort=\"0\" velocity=\"0\"/><dynamics damping=\"20\"/></joint>\n"
    "  <sidcar:sid joint=\"lift\" name=\"column\" k=\"1e4\" loss=\"0.05\" "
    "omega1=\"2\" offset=\"0.002\"/>\n"
    "</robot>\n";

static void test_mass_follows_the_offset(void) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(kXml, strlen(kXml), "hang.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  int i = sc_sim_sid_index(s, "column");
  ENSURE(i == 0 && sc_sim_sid_index(s, "none") == -1);
  int offset = sc_sim_input_id(s, "offset.column");
  ENSURE(offset >= 0);
  ENSURE(sc_sim_settle(s, &err));
  const double k = 1e4, sag = 9.81 / k, x0 = 0.002, rise = 0.01, c = 20.0;
  double pos[3];
  sc_sim_body_motion(s, 1, pos, NULL, NULL);
  printf("  settled at %.6f m (offset - m g / k = %.6f)\n", pos[2], x0 - sag);
  ENSURE_NEAR(pos[2], x0 - sag, 1e-6);
  double worst = 0.0;
  long n = (long)llround(2.0 / o.dt);
  for (long step = 1; step <= n; ++step) {
    double t = sc_sim_time(s);
    double off = x0 + rise * fmin(t, 1.0); // ramp 10 mm/s for 1 s, hold
    sc_sim_set_input(s, offset, off);
    ENSURE(sc_sim_step(s, &err));
    sc_sim_body_motion(s, 1, pos, NULL, NULL);
    if (t > 0.1 && t < 1.0) worst = fmax(worst, fabs(pos[2] - (off - sag)));
  }
  // Steady lag of a ramp u: c u / k = 2e-5 m, plus the SID loss term
  // (about tg k x at the ramp's deflection rate): allow 5e-5 m.
  printf("  ramp: worst |z - (offset - m g / k)| %.3g m (c u / k = %.3g); "
         "end %.9f m, want %.9f\n", worst, c * rise / k, pos[2],
         x0 + rise - sag);
  ENSURE(worst < 5e-5);
  ENSURE_NEAR(pos[2], x0 + rise - sag, 2e-6);
  ENSURE_NEAR(sc_sim_axis_sid(s, i)->offset, x0 + rise, 1e-15);
  ENSURE(!sc_sim_set_input(s, offset, NAN)); // ignored
  ENSURE(sc_sim_step(s, &err));
  ENSURE_NEAR(sc_sim_axis_sid(s, i)->offset, x0 + rise, 1e-15);
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_mass_follows_the_offset, filter);
  TEST_MAIN_END();
}
