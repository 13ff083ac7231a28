// The real-time factor of vehicles/engine_start.yaml on
// vehicles/powertrain.urdf at dt = 1e-4 s, and where the time goes: force
// elements (engine, four 6-channel SID mounts), ODE's step, recording (a
// CSV row every 10 steps, as sidcar run does). dWorldStep against
// dWorldQuickStep (20, 50 iterations): speed, and accuracy as the worst
// piston position error against the slider-crank formula and the idle
// speed reached. Usage: engine_start_bench [repeats]
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ode/ode.h>

#include "sidcar/recorder.h"
#include "sidcar/sim.h"
#include "sidcar/sim_engine.h"
#include "sidcar/sim_kind.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct Result {
  double forces, step, record, total, sim_s, kin_err, idle_rpm;
} Result;

static double pin_height(const scEngine *e, double alpha) {
  double r = e->r, l = e->p.conrod, sn = sin(alpha);
  return r * cos(alpha) + sqrt(l * l - r * r * sn * sn);
}

static int run(const scModel *m, int quick, int iters, Result *res) {
  scError err = {{0}};
  scSimOptions o = sc_sim_default_options();
  o.quickstep = quick;
  o.quickstep_iters = iters;
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s || !sc_sim_settle(s, &err)) {
    fprintf(stderr, "  (%s)\n", err.message);
    sc_sim_destroy(s);
    return 2;
  }
  scRecorder *rec = sc_recorder_create(s, "/tmp", &err);
  if (!rec) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  const scEngine *e = sc_sim_engine_model(s, 0);
  dJointID crank = sc_sim_joint(s, sc_model_joint_index(m, "crank"));
  dJointID bore[4];
  for (int c = 0; c < 4; ++c) {
    char n[16];
    snprintf(n, sizeof n, "bore%d", c + 1);
    bore[c] = sc_sim_joint(s, sc_model_joint_index(m, n));
  }
  Result r = {0};
  int starter = sc_sim_input_id(s, "starter"), fuel = sc_sim_input_id(s, "fuel");
  long n = (long)llround(2.5 / o.dt);
  double rpm_sum = 0;
  long rpm_n = 0;
  scSimProfile prof = {0};
  sc_sim_set_profile(s, &prof);
  double t_start = now();
  for (long k = 1; k <= n; ++k) {
    double t = sc_sim_time(s);
    sc_sim_set_input(s, starter, t >= 0.1 && t < 0.8);
    sc_sim_set_input(s, fuel, t >= 0.3);
    if (!sc_sim_step(s, &err)) {
      fprintf(stderr, "%s\n", err.message);
      return 1;
    }
    double t2 = now();
    if (k % 10 == 0 && !sc_recorder_row(rec, &err)) return 1;
    r.record += now() - t2;
    double th = dJointGetHingeAngle(crank);
    // (a reduced engine has no sliders: its pistons are exact)
    for (int c = 0; c < 4 && bore[c]; ++c) {
      double x = dJointGetSliderPosition(bore[c]);
      double x0 = pin_height(e, sc_engine_cyl_alpha(e, c, 0.0));
      double err_c = fabs(x - (pin_height(e, sc_engine_cyl_alpha(e, c, th)) - x0));
      if (err_c > r.kin_err) r.kin_err = err_c;
    }
    if (t > 2.0) {
      rpm_sum += dJointGetHingeAngleRate(crank) * 30 / M_PI;
      rpm_n++;
    }
  }
  r.total = now() - t_start;
  r.forces = prof.forces;
  r.step = prof.step;
  r.sim_s = sc_sim_time(s);
  r.idle_rpm = rpm_sum / (double)rpm_n;
  *res = r;
  sc_recorder_destroy(rec);
  sc_sim_destroy(s);
  return 0;
}

// The model with its piston pins as spherical loops (3 rows instead of 5,
// 1 redundant row a slider-crank instead of 3).
// reduced: the same file with the engine model="reduced" (issue 13): the
// pistons and con-rods reduced coordinates of the crank angle.
static scModel *load_variant(bool reduced) {
  FILE *f = fopen(SIDCAR_SOURCE_DIR "/vehicles/powertrain.urdf", "rb");
  if (!f) return NULL;
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = 0;
  static char out[(1 << 16) + 32];
  if (reduced) {
    const char *tag = "<sidcar:engine name=\"engine\"";
    char *p = strstr(buf, tag);
    if (!p) return NULL;
    size_t head = (size_t)(p - buf) + strlen(tag);
    snprintf(out, sizeof out, "%.*s model=\"reduced\"%s", (int)head, buf,
             buf + head);
  } else {
    for (char *p = buf; (p = strstr(p, "type=\"revolute\" link1=\"rod")); )
      memcpy(p, "type=\"spherical\"link1=\"rod", 26);
    snprintf(out, sizeof out, "%s", buf);
  }
  n = strlen(out);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(out, n, "powertrain-variant",
                                         SIDCAR_SOURCE_DIR "/vehicles", NULL,
                                         &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(SIDCAR_SOURCE_DIR "/vehicles/powertrain.urdf",
                                  NULL, &err);
  scModel *ms = load_variant(false), *mr = load_variant(true);
  if (!m || !ms || !mr) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  const scModel *models[3] = {m, ms, mr};
  const struct { const char *name; int quick, iters, which; } cases[] = {
      {"dWorldStep", 0, 0, 0},
      {"dWorldQuickStep 50", 1, 50, 0},
      {"dWorldQuickStep 20", 1, 20, 0},
      {"dWorldStep, ball pin", 0, 0, 1},
      {"dWorldStep, reduced", 0, 0, 2},
  };
  printf("engine_start (2.5 s at dt = 1e-4 s), best of %d; times in s\n",
         repeats);
  printf("%-20s %7s %7s %7s %7s %7s %6s %10s %9s\n", "stepper", "total",
         "forces", "step", "record", "other", "RTF", "piston err", "idle rpm");
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    Result best = {0};
    for (int k = 0; k < repeats; ++k) {
      Result r;
      int rc = run(models[cases[c].which], cases[c].quick, cases[c].iters,
                   &r);
      if (rc == 2) break;
      if (rc) return 1;
      if (k == 0 || r.total < best.total) best = r;
    }
    if (best.total == 0.0) {
      printf("%-20s does not reach static equilibrium\n", cases[c].name);
      continue;
    }
    printf("%-20s %7.3f %7.3f %7.3f %7.3f %7.3f %6.2f %10.2e %9.1f\n",
           cases[c].name, best.total, best.forces, best.step, best.record,
           best.total - best.forces - best.step - best.record,
           best.sim_s / best.total, best.kin_err, best.idle_rpm);
  }
  sc_model_free(m);
  sc_model_free(ms);
  sc_model_free(mr);
  return 0;
}
