// sidcar:damper in a simulation: a mass falling on a vertical slider with a
// linear damper reaches m g / c as 1 - exp(-c t / m); the recorded rate and
// force (F v >= 0) and their units on a hinge; the stability check at build
// time; the loader's errors with file:line.
#include <stdio.h>

#include "sidcar/sim.h"
#include "../test.h"

static const char *kHead =
    "<robot name=\"d\">\n"
    "  <link name=\"world\"/>\n"
    "  <link name=\"mass\"><inertial><mass value=\"%g\"/><inertia ixx=\"0.1\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n"
    "  <joint name=\"%s\" type=\"%s\"><parent link=\"world\"/><child "
    "link=\"mass\"/><axis xyz=\"%s\"/><limit lower=\"-100\" upper=\"100\" "
    "effort=\"0\" velocity=\"0\"/></joint>\n";

// A one-joint model with `damper` (an element line) added; NULL with err.
static scModel *model(double mass, const char *type, const char *axis,
                      const char *damper, scError *err) {
  static char xml[4096];
  int n = snprintf(xml, sizeof xml, kHead, mass, "strut", type, axis);
  snprintf(xml + n, sizeof xml - (size_t)n, "%s\n</robot>\n", damper);
  return sc_model_load_urdf_string(xml, strlen(xml), "d.urdf", NULL, NULL,
                                   err);
}

static const double *probe(const scSim *s, const char *name) {
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), name) == 0)
      return sc_sim_probe_source(s, i);
  return NULL;
}

static void test_falling_mass_reaches_terminal_velocity(void) {
  const double m = 2.0, c = 40.0, g = 9.81;
  scError err = {{0}};
  scModel *mod = model(m, "prismatic", "0 0 1",
                       "  <sidcar:damper name=\"shock\" joint=\"strut\" "
                       "c=\"40\"/>", &err);
  if (!mod) fprintf(stderr, "%s\n", err.message);
  ENSURE(mod);
  ENSURE(mod->ndamper == 1 && mod->damper[0].curve.k == c);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(mod, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  const double *rate = probe(s, "shock.rate[m/s]");
  const double *force = probe(s, "shock.force[N]");
  ENSURE(rate && force);
  double worst = 0.0, pmin = 1e300;
  for (int i = 1; i <= 5000; ++i) { // 0.5 s = 10 m / c
    ENSURE(sc_sim_step(s, &err));
    double t = i * o.dt, vel[3];
    sc_sim_body_motion(s, 1, NULL, vel, NULL);
    double v = vel[2];
    double exact = -(m * g / c) * (1.0 - exp(-c * t / m));
    worst = fmax(worst, fabs(v - exact));
    pmin = fmin(pmin, *force * *rate);
  }
  // The force read at the start of the last step, at the rate then.
  ENSURE_NEAR(*force, c * *rate, 1e-9);
  double vt = m * g / c;
  printf("  terminal %.6f m/s (m g / c %.6f); max |v - exact| %.3g m/s; "
         "min F v %.3g W\n", -*rate, vt, worst, pmin);
  // First order in dt: (c dt / m) / 2 of the terminal velocity at most.
  ENSURE(worst <= 0.5 * (c * o.dt / m) * vt);
  ENSURE(pmin >= 0.0);
  sc_sim_destroy(s);
  sc_model_free(mod);
}

static void test_hinge_columns_and_asymmetric_curve(void) {
  scError err = {{0}};
  scModel *mod = model(3.0, "continuous", "0 1 0",
                       "  <sidcar:damper joint=\"strut\" curve=\" -2:-10 "
                       "0:0  1:30 \"/>", &err);
  if (!mod) fprintf(stderr, "%s\n", err.message);
  ENSURE(mod);
  ENSURE(strcmp(mod->damper[0].name, "strut") == 0);
  ENSURE(mod->damper[0].curve.count == 3);
  scSimOptions o = sc_sim_default_options();
  o.gravity[2] = 0.0;
  scSim *s = sc_sim_create(mod, &o, &err);
  ENSURE(s);
  ENSURE(probe(s, "strut.rate[rad/s]") && probe(s, "strut.force[N*m]"));
  sc_sim_destroy(s);
  sc_model_free(mod);
}

// 0.01 kg against c = 1e3 N s/m: c dt / m = 10 at dt = 1e-4 s.
static void test_unstable_step_is_refused(void) {
  scError err = {{0}};
  scModel *mod = model(0.01, "prismatic", "0 0 1",
                       "  <sidcar:damper name=\"hard\" joint=\"strut\" "
                       "c=\"1e3\"/>", &err);
  ENSURE(mod);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(mod, &o, &err);
  printf("  %s\n", err.message);
  ENSURE(!s);
  ENSURE(strstr(err.message, "d.urdf:5: sidcar:damper 'hard'"));
  ENSURE(strstr(err.message, "c dt / m = 10 >= 2"));
  ENSURE(strstr(err.message, "take dt < 2e-05 s"));
  o.dt = 1e-5; // c dt / m = 1: passes
  s = sc_sim_create(mod, &o, &err);
  ENSURE(s);
  sc_sim_destroy(s);
  sc_model_free(mod);
}

static void test_loader_errors(void) {
  static const struct {
    const char *damper, *expect;
  } bad[] = {
      {"<sidcar:damper joint=\"strut\"/>", "missing attribute 'curve'"},
      {"<sidcar:damper joint=\"strut\" c=\"1\" curve=\"0:0 1:1\"/>",
       "exclude each other"},
      {"<sidcar:damper joint=\"strut\" c=\"-1\"/>", "'c' must be >= 0"},
      {"<sidcar:damper joint=\"strut\" curve=\"-1:-5 1:5\"/>",
       "must pass through 0:0"},
      {"<sidcar:damper joint=\"strut\" curve=\"0:0 1:5 2:4\"/>",
       "point 3 has F = 4 after 5"},
      {"<sidcar:damper joint=\"strut\" curve=\"0:0 0:5\"/>",
       "v must increase strictly"},
      {"<sidcar:damper joint=\"strut\" curve=\"0:0 1-5\"/>",
       "point 2 '1-5' is not v:F"},
      {"<sidcar:damper joint=\"strut\" curve=\"0:0 1:x\"/>",
       "point 2 '1:x' is not a number"},
      {"<sidcar:damper joint=\"strut\" curve=\"0:0\"/>", "at least 2 points"},
      {"<sidcar:damper joint=\"nope\" c=\"1\"/>", "unknown joint 'nope'"},
      {"<sidcar:damper joint=\"strut\" c=\"1\" k=\"1\"/>", "'k'"},
      {"<sidcar:damper name=\"a\" joint=\"strut\" c=\"1\"/>"
       "<sidcar:damper name=\"a\" joint=\"strut\" c=\"2\"/>",
       "already exists (line 5)"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    scError err = {{0}};
    scModel *mod = model(1.0, "prismatic", "0 0 1", bad[i].damper, &err);
    printf("  %s\n", err.message);
    ENSURE(!mod);
    ENSURE(strncmp(err.message, "d.urdf:5: ", 10) == 0);
    ENSURE(strstr(err.message, bad[i].expect));
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_falling_mass_reaches_terminal_velocity, filter);
  RUN_TEST(test_hinge_columns_and_asymmetric_curve, filter);
  RUN_TEST(test_unstable_step_is_refused, filter);
  RUN_TEST(test_loader_errors, filter);
  TEST_MAIN_END();
}
