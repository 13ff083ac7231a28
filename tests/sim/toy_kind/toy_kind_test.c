// A kind added from outside the library (toy_spring.h): registered once
// (the row), it loads from a URDF with file:line errors, builds, takes an
// input, adds its force in the step and records its probe. The physics
// shows it acts: a disc of inertia I on the toy spring oscillates at
// sqrt(k / I), and settles at the zero angle the input gives.
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "sidcar/run.h"
#include "toy_spring.h"
#include "../../test.h"

static const double kI = 0.02, kK = 8.0; // [kg m^2], [N m/rad]

// damping [N m s/rad] on the hinge: the settle needs some (see
// test_input_from_a_scenario).
static scModel *load(const char *spring, double damping, scError *err) {
  char xml[2048];
  // A disc on a vertical hinge (gravity along the axis: no moment).
  snprintf(xml, sizeof xml,
           "<robot name='toy'><link name='world'/>"
           "<link name='disc'><inertial><mass value='1'/>"
           "<inertia ixx='0.01' iyy='0.01' izz='%g' ixy='0' ixz='0' iyz='0'/>"
           "</inertial></link>"
           "<joint name='spin' type='continuous'><parent link='world'/>"
           "<child link='disc'/><axis xyz='0 0 1'/>"
           "<dynamics damping='%g'/></joint>\n%s\n</robot>",
           kI, damping, spring);
  return sc_model_load_urdf_string(xml, strlen(xml), "toy.urdf", NULL, NULL,
                                   err);
}

static void test_oscillates_at_sqrt_k_over_i(void) {
  scError err = {{0}};
  scModel *m = load("<sidcar:toy_spring name='s' joint='spin' k='8'/>", 0.0,
                    &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m && sc_model_ext_count(m, "sidcar:toy_spring") == 1);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  int zero = sc_sim_input_id(s, "toy_spring.s.zero");
  ENSURE(zero >= 0);
  // Released from 0.1 rad with the zero at 0: count the zero crossings.
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "spin"), 0.0, &err));
  sc_sim_set_input(s, zero, -0.1); // the disc starts 0.1 rad off its zero
  double prev = 0.1, t_first = -1, t_last = -1;
  int crossings = 0;
  for (long i = 0; i < 40000; ++i) { // 4 s
    ENSURE(sc_sim_step(s, &err));
    double torque = *sc_sim_probe_source(s, sc_sim_probe_count(s) - 1);
    double x = -torque / kK; // angle - zero
    if (prev > 0 && x <= 0) {
      if (t_first < 0) t_first = sc_sim_time(s);
      t_last = sc_sim_time(s);
      ++crossings;
    }
    prev = x;
  }
  double period = (t_last - t_first) / (crossings - 1);
  double want = 2 * M_PI * sqrt(kI / kK);
  printf("  period %.5f s, 2 pi sqrt(I / k) = %.5f s (%d crossings)\n",
         period, want, crossings);
  // A crossing is found to within one step (1e-4 s) at each end.
  ENSURE(crossings >= 10);
  ENSURE_NEAR(period, want, 2e-4 / (crossings - 1) + 1e-4 * want);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// Through sc_run with a scenario binding the toy's input: the settle
// finds the disc at the zero angle the input gives at t = 0. (The hinge
// has damping, 0.4 N m s/rad, critical for k and I: ODE's world damping,
// which sc_sim_settle sets, reaches only bodies created after it is set,
// so an undamped spring would ring through the settle.)
static void test_input_from_a_scenario(void) {
  scError err = {{0}};
  scModel *m = load("<sidcar:toy_spring name='s' joint='spin' k='8'/>",
                    2.0 * sqrt(kK * kI), &err);
  ENSURE(m);
  char path[] = "/tmp/toy_kind_test.XXXXXX";
  int fd = mkstemp(path);
  ENSURE(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs("inputs:\n  toy_spring.s.zero: [[0, 0.3]]\n", f);
  fclose(f);
  scScenario *sc = sc_scenario_load(path, &err);
  ENSURE(sc);
  scSimOptions o = sc_sim_default_options();
  scRunOptions ro;
  sc_run_defaults(sc, &o, &ro);
  ro.duration_s = 0.01;
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  scSimInputs *in = sc_sim_inputs_create(s, sc, &err);
  ENSURE(in);
  ro.inputs = in;
  scRunResult r;
  bool ran = sc_run(s, &ro, &r);
  if (!ran) fprintf(stderr, "%s\n", r.error.message);
  ENSURE(ran);
  scPose p = sc_sim_link_pose(s, sc_model_link_index(m, "disc"));
  double angle = 2 * atan2(p.q[3], p.q[0]);
  printf("  settled at %.6f rad (zero 0.3)\n", angle);
  ENSURE_NEAR(angle, 0.3, 1e-5); // settle_speed 1e-6 rad/s over 10 ms
  sc_sim_inputs_free(in);
  sc_sim_destroy(s);
  // Out of its range: the scenario is refused, naming the line.
  f = fopen(path, "w");
  fputs("inputs:\n  toy_spring.s.zero: [[0, 4]]\n", f);
  fclose(f);
  sc_scenario_free(sc);
  sc = sc_scenario_load(path, &err);
  ENSURE(sc);
  s = sc_sim_create(m, &o, &err);
  ENSURE(s && sc_sim_inputs_create(s, sc, &err) == NULL);
  printf("  %s\n", err.message);
  ENSURE(strstr(err.message, ":2: input 'toy_spring.s.zero': 4 rad"));
  sc_sim_destroy(s);
  sc_scenario_free(sc);
  unlink(path);
  sc_model_free(m);
}

static void test_bad_element_names_file_and_line(void) {
  scError err = {{0}};
  ENSURE(!load("<sidcar:toy_spring name='s' joint='spin' k='-1'/>", 0, &err));
  printf("  %s\n", err.message);
  ENSURE(strcmp(err.message, "toy.urdf:2: sidcar:toy_spring 's': 'k' must "
                             "be > 0 (got -1)") == 0);
  ENSURE(!load("<sidcar:toy_spring name='s' joint='nope' k='1'/>", 0, &err));
  ENSURE(strstr(err.message, "toy.urdf:2:") && strstr(err.message, "nope"));
  ENSURE(!load("<sidcar:toy_spring name='s' joint='spin' k='1' c='2'/>", 0, &err));
  ENSURE(strstr(err.message, "toy.urdf:2:") && strstr(err.message, "'c'"));
  // Registering a taken name fails.
  ENSURE(!sc_model_register_ext("sidcar:toy_spring", NULL, NULL));
  ENSURE(!sc_model_register_ext("sidcar:sid", NULL, NULL));
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  // The row: one model kind and one sim kind.
  if (!toy_spring_register_model() || !sc_sim_register_kind(&toy_spring_kind)) {
    fprintf(stderr, "toy kind: registration failed\n");
    return 1;
  }
  RUN_TEST(test_oscillates_at_sqrt_k_over_i, filter);
  RUN_TEST(test_input_from_a_scenario, filter);
  RUN_TEST(test_bad_element_names_file_and_line, filter);
  TEST_MAIN_END();
}
