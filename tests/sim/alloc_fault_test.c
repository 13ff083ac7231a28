// Every allocation sc_sim_create makes (the structure, each kind's build,
// the force registry, probes, inputs) is made to fail in turn
// (sidcar/alloc.h): each failure must end the create with "out of memory"
// and free what was built (ASan's leak check runs this in CI), never be
// ignored (an element that silently does nothing). Models: the global car
// (sid, bushings, collision and ground, gears, engine, tires, clutch,
// dampers, shafts, brakes, vehicle), the driveline (crank torque, drive)
// and the mount rig (drive).
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/sim.h"
#include "../test.h"

static void fail_each_allocation(const char *file) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(file, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  long k = 1;
  for (;; ++k) {
    sc_alloc_fail_at(k);
    scError e = {{0}};
    scSim *s = sc_sim_create(m, &o, &e);
    bool hit = sc_alloc_failure_hit();
    sc_alloc_fail_at(0);
    if (!hit) { // every allocation passed: the whole sim was built
      ENSURE(s);
      sc_sim_destroy(s);
      break;
    }
    if (s || !strstr(e.message, "out of memory")) {
      fprintf(stderr, "%s: allocation %ld failed, and sc_sim_create %s: "
              "'%s'\n", file, k, s ? "succeeded" : "said", e.message);
      sc_sim_destroy(s);
    }
    ENSURE(!s && strstr(e.message, "out of memory"));
  }
  printf("  %s: each of %ld allocations reported when it fails\n",
         strrchr(file, '/') + 1, k - 1);
  ENSURE(k > 15); // at least one a kind: the table has 15
  sc_model_free(m);
}

static void test_global_car(void) {
  fail_each_allocation(SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf");
}

static void test_driveline(void) {
  fail_each_allocation(SIDCAR_SOURCE_DIR "/vehicles/driveline.urdf");
}

static void test_mount_rig(void) {
  fail_each_allocation(SIDCAR_SOURCE_DIR "/vehicles/mount_rig.urdf");
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_global_car, filter);
  RUN_TEST(test_driveline, filter);
  RUN_TEST(test_mount_rig, filter);
  TEST_MAIN_END();
}
