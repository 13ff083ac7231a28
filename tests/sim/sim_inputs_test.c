// A scenario run through the library alone (sidcar/sim_inputs.h), without
// the CLI: tests/sim/sid_offset.yaml on tests/sim/sid_offset.urdf moves
// the spring's zero position by 10 mm, and the mass ends at offset - m g
// / k (as tests/sim/offset_cli.sh checks through `sidcar run`); an input
// that matches nothing is refused with the file, line and name.
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"
#include "../test.h"

static void test_scenario_without_the_cli(void) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/tests/sim/sid_offset.urdf",
                                  NULL, &err);
  scScenario *sc = sc_scenario_load(
      SIDCAR_SOURCE_DIR "/tests/sim/sid_offset.yaml", &err);
  if (!m || !sc) fprintf(stderr, "%s\n", err.message);
  ENSURE(m && sc);
  scSimOptions o = sc_sim_default_options();
  o.dt = sc->dt;
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  scSimInputs *in = sc_sim_inputs_create(s, sc, &err);
  ENSURE(in);
  sc_sim_inputs_apply(in, s, 0.0);
  ENSURE(sc_sim_settle(s, &err));
  ENSURE(sc_sim_inputs_spin(in, s, &err)); // none: nothing to do
  long n = (long)llround(sc->duration / o.dt);
  for (long i = 1; i <= n; ++i) {
    sc_sim_inputs_apply(in, s, sc_sim_time(s));
    ENSURE(sc_sim_step(s, &err));
  }
  double pos[3];
  sc_sim_body_motion(s, 1, pos, NULL, NULL);
  double want = 0.01 - 9.81 / 1e4;
  printf("  end z %.7f m, offset - m g / k %.7f m\n", pos[2], want);
  ENSURE_NEAR(pos[2], want, 2e-6);
  ENSURE_NEAR(sc_sim_axis_sid(s, 0)->offset, 0.01, 1e-15);
  sc_sim_destroy(s);
  sc_sim_inputs_free(in);
  sc_scenario_free(sc);
  sc_model_free(m);
}

static void test_unknown_input_names_file_and_line(void) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/tests/sim/sid_offset.urdf",
                                  NULL, &err);
  ENSURE(m);
  char path[] = "/tmp/sim_inputs_test.XXXXXX";
  int fd = mkstemp(path);
  ENSURE(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs("inputs:\n  offset.column: [[0, 0]]\n  offset.nope: [[0, 0]]\n", f);
  fclose(f);
  scScenario *sc = sc_scenario_load(path, &err);
  ENSURE(sc);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  ENSURE(sc_sim_inputs_create(s, sc, &err) == NULL);
  char want[256];
  snprintf(want, sizeof want, "%s:3: input 'offset.nope' does not match "
           "this model", path);
  printf("  %s\n", err.message);
  ENSURE(strncmp(err.message, want, strlen(want)) == 0);
  // No scenario: nothing bound, applying does nothing.
  scSimInputs *none = sc_sim_inputs_create(s, NULL, &err);
  ENSURE(none);
  sc_sim_inputs_free(none);
  sc_sim_destroy(s);
  sc_scenario_free(sc);
  unlink(path);
  sc_model_free(m);
}

// The global car's input vector (more inputs than the first allocation
// holds): every input's name resolves to its own id, with its unit and a
// range that holds its start value; the engine's aliases resolve too.
static void test_input_vector_of_the_car(void) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf",
                                  NULL, &err);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(s);
  int n = sc_sim_input_count(s);
  printf("  %d inputs\n", n);
  ENSURE(n > 64);
  for (int i = 0; i < n; ++i) {
    const scSimInputDef *d = sc_sim_input_def(s, i);
    ENSURE(sc_sim_input_id(s, d->name) == i);
    ENSURE(d->unit && d->unit[0]);
    ENSURE(d->lo <= sc_sim_input_value(s, i) && sc_sim_input_value(s, i) <= d->hi);
  }
  ENSURE(sc_sim_input_id(s, "starter") == sc_sim_input_id(s, "engine.starter"));
  int clutch = sc_sim_input_id(s, "clutch.clutch");
  ENSURE(clutch >= 0 && sc_sim_input_value(s, clutch) == 1.0);
  ENSURE(!sc_sim_set_input(s, clutch, 1.5)); // clamped, and said so
  ENSURE(sc_sim_input_value(s, clutch) == 1.0);
  int gear = sc_sim_input_id(s, "gear");
  ENSURE(gear >= 0 && sc_sim_input_def(s, gear)->hi == 2.0);
  ENSURE(sc_sim_set_input(s, gear, 1.4) && sc_sim_input_value(s, gear) == 1.0);
  ENSURE(sc_sim_input_id(s, "nope") == -1 && !sc_sim_set_input(s, -1, 0));
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_scenario_without_the_cli, filter);
  RUN_TEST(test_unknown_input_names_file_and_line, filter);
  RUN_TEST(test_input_vector_of_the_car, filter);
  TEST_MAIN_END();
}
