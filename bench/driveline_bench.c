// Real-time factor of the driveline run-up (vehicles/driveline.urdf with
// vehicles/driveline_runup.yaml) at dt = 1e-4 s, against baselines from
// the same run: the same model with the pendulums locked (4 bodies and 4
// hinges fewer), and each with dWorldQuickStep. Build with
// -DCMAKE_BUILD_TYPE=Release; run build-bench/bench/driveline_bench
// [repeats] (best of 3 by default). Recorded in docs/driveline.md.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sidcar/scenario.h"
#include "sidcar/sim.h"

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *t = malloc((size_t)n + 1);
  if (t && fread(t, 1, (size_t)n, f) != (size_t)n) {
    free(t);
    t = NULL;
  }
  if (t) t[n] = 0;
  fclose(f);
  return t;
}

static void lock_pendulums(char *t) {
  for (char *p = strstr(t, "type=\"continuous\""); p;
       p = strstr(p + 1, "type=\"continuous\"")) {
    char *name = p;
    while (name > t && strncmp(name, "name=\"cpva_pivot_", 17) != 0 &&
           *name != '<')
      --name;
    if (strncmp(name, "name=\"cpva_pivot_", 17) == 0)
      memcpy(p, "type=\"fixed\"     ", 17); // same length: blanks after
  }
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// Simulated seconds per wall second of the run-up, best of `repeats`.
static double rtf(const char *text, const scScenario *sc, bool quick,
                  int repeats) {
  double best = 0.0;
  for (int rep = 0; rep < repeats; ++rep) {
    scError err = {{0}};
    scModel *m = sc_model_load_urdf_string(text, strlen(text), "driveline",
                                           NULL, NULL, &err);
    scSimOptions o = sc_sim_default_options();
    o.dt = 1e-4;
    o.quickstep = quick;
    scSim *s = m ? sc_sim_create(m, &o, &err) : NULL;
    // No settling: at the zero configuration nothing is deflected, and
    // gravity acts along the axes (QuickStep would not settle to 1e-6).
    if (!s) {
      fprintf(stderr, "%s\n", err.message);
      exit(1);
    }
    sc_sim_spin(s, sc_model_joint_index(m, "crank_bearing"),
                sc_scenario_value(sc_scenario_find(sc, "spin.crank_bearing"),
                                  0.0, NULL), &err);
    const scScenarioInput *tq = sc_scenario_find(sc, "crank_torque.engine");
    int crank = sc_sim_input_id(s, "crank_torque.engine");
    const scScenarioInput *sl = sc_scenario_find(sc, "torque.vehicle_l.z");
    int vl = sc_model_link_index(m, "vehicle_l"), vr = sc_model_link_index(m, "vehicle_r");
    long steps = (long)(sc->duration / o.dt + 0.5);
    double t0 = now();
    for (long i = 0; i < steps; ++i) {
      double t = sc_sim_time(s), slope[3] = {0, 0, sc_scenario_value(sl, t, NULL)};
      sc_sim_set_input(s, crank, sc_scenario_value(tq, t, NULL));
      sc_sim_add_link_torque(s, vl, slope);
      sc_sim_add_link_torque(s, vr, slope);
      if (!sc_sim_step(s, &err)) {
        fprintf(stderr, "%s\n", err.message);
        exit(1);
      }
    }
    double wall = now() - t0, f = sc_sim_time(s) / wall;
    if (f > best) best = f;
    sc_sim_destroy(s);
    sc_model_free(m);
  }
  return best;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  if (repeats < 1) repeats = 1;
  char *text = read_text(SIDCAR_SOURCE_DIR "/vehicles/driveline.urdf");
  scError err = {{0}};
  scScenario *sc = sc_scenario_load(SIDCAR_SOURCE_DIR "/vehicles/driveline_runup.yaml", &err);
  if (!text || !sc) {
    fprintf(stderr, "cannot read the driveline files: %s\n", err.message);
    return 1;
  }
  char *locked = strdup(text);
  lock_pendulums(locked);
  double full = rtf(text, sc, false, repeats), base = rtf(locked, sc, false, repeats);
  double fullq = rtf(text, sc, true, repeats), baseq = rtf(locked, sc, true, repeats);
  printf("driveline run-up, %.1f s at dt = 1e-4 s (real-time factor, best of %d)\n",
         sc->duration, repeats);
  printf("  %-42s %8s %8s\n", "", "dWorldStep", "QuickStep");
  printf("  %-42s %8.1f %8.1f\n", "absorber (13 bodies, 12 hinges, 2 gears)", full, fullq);
  printf("  %-42s %8.1f %8.1f\n", "pendulums locked (9, 8, 2): baseline", base, baseq);
  printf("  %-42s %8.2f %8.2f\n", "ratio absorber / baseline", full / base, fullq / baseq);
  printf("  %-42s %8.1f us %5.1f us\n", "step (absorber)", 1e6 * 1e-4 / full, 1e6 * 1e-4 / fullq);
  free(text);
  free(locked);
  sc_scenario_free(sc);
  return 0;
}
