// The static settle of the global car (vehicles/global_car.urdf with
// startup_flat's inputs at t = 0, as `sidcar run` settles it): at rest to
// the settle's speed tolerance, with a force residual (the largest net
// force on a body over its weight, sc_sim_settle_force_residual) that a
// body at that speed can have, and the tires carrying the car's weight;
// a settle stopped early is seen by the residual; the settle's snapshot
// (what it steps back to when a coarse step diverges) holds the whole
// state.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/run.h"
#include "sidcar/sim_linear.h"
#include "sim_internal.h"
#include "../test.h"

static const double kG = 9.81; // the default gravity [m/s^2]

typedef struct Car {
  scModel *m;
  scScenario *sc;
  scSim *s;
  scSimInputs *in;
  scSimOptions o;
} Car;

// The car as `sidcar run --scenario startup_flat.yaml` makes it, with the
// settle's speed tolerance `settle_speed` [m/s or rad/s].
static bool car_make(Car *c, double settle_speed) {
  scError err = {{0}};
  memset(c, 0, sizeof *c);
  c->m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf",
                            NULL, &err);
  c->sc = c->m ? sc_scenario_load(
                     SIDCAR_SOURCE_DIR "/vehicles/startup_flat.yaml", &err)
               : NULL;
  c->o = sc_sim_default_options();
  scRunOptions ro;
  if (c->sc) {
    sc_run_defaults(c->sc, &c->o, &ro);
    c->o.settle_speed = settle_speed;
    c->s = sc_sim_create(c->m, &c->o, &err);
  }
  c->in = c->s ? sc_sim_inputs_create(c->s, c->sc, &err) : NULL;
  if (!c->in) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  sc_sim_inputs_apply(c->in, c->s, 0.0);
  return true;
}

static void car_free(Car *c) {
  sc_sim_inputs_free(c->in);
  sc_sim_destroy(c->s);
  sc_scenario_free(c->sc);
  sc_model_free(c->m);
}

// Sum of the probes whose names end with `suffix`.
static double probe_sum(const scSim *s, const char *suffix, int *count) {
  double sum = 0.0;
  size_t ns = strlen(suffix);
  *count = 0;
  for (int i = 0; i < sc_sim_probe_count(s); ++i) {
    const char *n = sc_sim_probe_name(s, i);
    size_t nn = strlen(n);
    if (nn >= ns && strcmp(n + nn - ns, suffix) == 0) {
      sum += *sc_sim_probe_source(s, i);
      ++*count;
    }
  }
  return sum;
}

static void test_car_settles_to_a_force_residual(void) {
  Car c;
  ENSURE(car_make(&c, sc_sim_default_options().settle_speed));
  scError err = {{0}};
  bool settled = sc_sim_settle(c.s, &err);
  if (!settled) fprintf(stderr, "%s\n", err.message);
  ENSURE(settled);
  double settle_s, speed;
  sc_sim_settle_result(c.s, &settle_s, &speed);
  double residual = sc_sim_settle_force_residual(c.s);
  printf("  settled in %.3f s simulated, fastest body %.3g m/s, force "
         "residual %.3g of a weight\n", settle_s, speed, residual);
  ENSURE(speed < c.o.settle_speed);
  // The bound: a motion the step resolves has omega dt < 2 (semi-implicit
  // Euler, explicit springs), so a body moving slower than v has |a| <
  // omega v < 2 v / dt: 2e-6 / 1e-4 s = 0.02 m/s^2, 0.2 % of g.
  double bound = 2.0 * c.o.settle_speed / (c.o.dt * kG);
  ENSURE(residual > 0.0 && residual <= bound);
  // The tires carry the car (on a flat road, the only support): the sum of
  // their loads is its weight, to within the net forces left on its bodies
  // (each at most `residual` of its own weight) and the settle's damping
  // (m v / 0.2 s at v < settle_speed: 5e-6 / 9.81 of a weight).
  double mass = 0.0;
  for (int b = 0; b < c.m->nbody; ++b)
    if (!c.m->body[b].is_world) mass += c.m->body[b].mass;
  int tires = 0;
  double load = probe_sum(c.s, ".load[N]", &tires);
  double weight = mass * kG;
  printf("  4 tires carry %.3f N of a weight of %.3f N (%.3g)\n", load,
         weight, load / weight - 1.0);
  ENSURE(tires == 4);
  ENSURE_NEAR(load, weight,
              (residual + c.o.settle_speed / (0.2 * kG)) * weight);
  car_free(&c);
}

// The residual sees a settle stopped before the rest: with a tolerance of
// 10 m/s the car is "still" from the first step, 0.1 s into its fall onto
// its springs, and its bodies carry net forces of the order of their
// weight.
static void test_residual_sees_an_early_stop(void) {
  Car c;
  ENSURE(car_make(&c, 10.0));
  scError err = {{0}};
  ENSURE(sc_sim_settle(c.s, &err));
  double settle_s, speed;
  sc_sim_settle_result(c.s, &settle_s, &speed);
  double residual = sc_sim_settle_force_residual(c.s);
  printf("  stopped at %.3f s, force residual %.3g of a weight\n", settle_s,
         residual);
  ENSURE(settle_s < 0.11);
  ENSURE(residual > 2.0 * sc_sim_default_options().settle_speed /
                        (c.o.dt * kG));
  car_free(&c);
}

// The snapshot holds everything a step carries to the next: 200 steps
// from it, twice, are the same 200 steps, every body's motion equal to the
// bit (the engine cranking, the tires, SID states and gears moving). Both
// from a restore: restoring re-places the gear meshes at the bodies' pose
// (gear.c's load, as for a saved state), 300 steps on from where they were
// placed, which moves the differential's bodies by about 1e-9 m in 200
// steps against the run never restored.
static void test_snapshot_is_the_whole_state(void) {
  Car c;
  ENSURE(car_make(&c, sc_sim_default_options().settle_speed));
  scError err = {{0}};
  for (int k = 0; k < 300; ++k) {
    sc_sim_inputs_apply(c.in, c.s, sc_sim_time(c.s));
    ENSURE(sc_sim_step(c.s, &err));
  }
  size_t n = 0;
  unsigned char *snap = scs_snapshot_take(c.s, &n);
  ENSURE(snap && n > 0);
  double *a = NULL, *b = NULL;
  for (int pass = 0; pass < 2; ++pass) {
    ENSURE(scs_snapshot_restore(c.s, snap, n, &err));
    for (int k = 0; k < 200; ++k) {
      sc_sim_inputs_apply(c.in, c.s, 0.03 + 1e-4 * k);
      ENSURE(sc_sim_step(c.s, &err));
    }
    *(pass ? &b : &a) = sc_sim_state_save(c.s);
  }
  ENSURE(a && b);
  ENSURE(memcmp(a, b, (size_t)c.m->nbody * 13 * sizeof *a) == 0);
  free(a);
  free(b);
  free(snap);
  car_free(&c);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_car_settles_to_a_force_residual, filter);
  RUN_TEST(test_residual_sees_an_early_stop, filter);
  RUN_TEST(test_snapshot_is_the_whole_state, filter);
  TEST_MAIN_END();
}
