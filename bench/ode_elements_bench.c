// Benchmark: per-step cost of the SID force elements (sc_ode_bushing_apply)
// against ODE's step alone, in the same run, for dWorldStep and
// dWorldQuickStep (20 iterations). Ratios are the figure of merit; the
// absolute microseconds depend on the machine.
//
// Models (gravity on, dt = 1 ms, every channel SID: tg(phi) = 0.2,
// omega_1 = omega_2 = 2 1/s):
//   chain30       30 boxes (1 kg, 0.1 x 0.1 x 0.3 m) hanging from the world,
//                 joined end to end by 30 bushings only (world-1, 1-2, ...).
//                 ODE has no constraint rows: its step is bodies only.
//   chain30+ball  the same chain with a ball joint at every bushing too
//                 (90 constraint rows); the bushings' rotation channels
//                 carry the bending, the translations read ~0.
//   block3        a 150 kg block on three bushings to the world (an engine
//                 on three mounts).
// Each step: elements (timed), then the ODE step (timed separately). The
// clock's own cost is measured and taken off both.
//
// Usage: ode_elements_bench [steps [repeats]]
#include <errno.h>
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sidcar/ode_sid.h"

enum {
  kChainBodies = 30,
  kMaxBushings = 32,
  kDefaultSteps = 3000,
  kDefaultRepeats = 5,
  kWarmup = 200,
};

static const double kDt = 1e-3; // [s]

typedef enum Model { MODEL_CHAIN, MODEL_CHAIN_BALL, MODEL_BLOCK } Model;
static const char *const kModelName[3] = {"chain30", "chain30+ball", "block3"};

typedef struct World {
  dWorldID world;
  dJointGroupID joints;
  dBodyID bodies[kChainBodies];
  int nbodies;
  scOdeBushing bushings[kMaxBushings];
  int nbushings;
  scSidParams trans, rot;
} World;

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static void add_bushing(World *w, dBodyID b1, dBodyID b2, const double p[3]) {
  scBushingDef def;
  memset(&def, 0, sizeof def);
  def.body1 = b1;
  def.body2 = b2;
  if (b1) {
    // frame 1 at the world point p, axes of body1
    dVector3 local;
    dBodyGetPosRelPoint(b1, p[0], p[1], p[2], local);
    for (int i = 0; i < 3; ++i) def.pos1[i] = local[i];
  } else {
    for (int i = 0; i < 3; ++i) def.pos1[i] = p[i];
  }
  def.quat1[0] = 1.0;
  for (int c = 0; c < 6; ++c) def.channel[c] = c < 3 ? &w->trans : &w->rot;
  sc_ode_bushing_frame2_from_frame1(&def);
  scError err = {{0}};
  if (!sc_ode_bushing_init(&w->bushings[w->nbushings++], &def, &err)) {
    fprintf(stderr, "ode_elements_bench: %s\n", err.message);
    exit(1);
  }
}

static void build(World *w, Model model) {
  memset(w, 0, sizeof *w);
  w->world = dWorldCreate();
  w->joints = dJointGroupCreate(0);
  dWorldSetGravity(w->world, 0, 0, -9.81);
  dWorldSetQuickStepNumIterations(w->world, 20);
  if (model == MODEL_BLOCK) {
    w->trans = sc_sid_default(1e5, 0.2, 2.0);
    w->rot = sc_sid_default(2e3, 0.2, 2.0);
    dBodyID b = dBodyCreate(w->world);
    dMass m;
    dMassSetBoxTotal(&m, 150.0, 0.6, 0.5, 0.4);
    dBodySetMass(b, &m);
    dBodySetPosition(b, 0, 0, 0.5);
    dBodySetAngularVel(b, 0.5, -0.3, 0.2);
    w->bodies[w->nbodies++] = b;
    const double mounts[3][3] = {
        {0.25, 0.2, 0.3}, {0.25, -0.2, 0.3}, {-0.25, 0.0, 0.3}};
    for (int i = 0; i < 3; ++i) add_bushing(w, 0, b, mounts[i]);
    return;
  }
  w->trans = sc_sid_default(5e4, 0.2, 2.0);
  w->rot = sc_sid_default(200.0, 0.2, 2.0);
  const double len = 0.3;
  for (int i = 0; i < kChainBodies; ++i) {
    dBodyID b = dBodyCreate(w->world);
    dMass m;
    dMassSetBoxTotal(&m, 1.0, 0.1, 0.1, len);
    dBodySetMass(b, &m);
    dBodySetPosition(b, 0, 0, -len * (i + 0.5));
    w->bodies[w->nbodies++] = b;
    double top[3] = {0, 0, -len * i};
    dBodyID parent = i ? w->bodies[i - 1] : 0;
    add_bushing(w, parent, b, top);
    if (model == MODEL_CHAIN_BALL) {
      dJointID j = dJointCreateBall(w->world, w->joints);
      dJointAttach(j, b, parent);
      dJointSetBallAnchor(j, top[0], top[1], top[2]);
    }
  }
  // set it swinging
  dBodySetLinearVel(w->bodies[kChainBodies - 1], 1.0, 0.5, 0.0);
}

static void destroy(World *w) {
  dJointGroupDestroy(w->joints);
  dWorldDestroy(w->world);
}

static void apply_all(World *w) {
  for (int i = 0; i < w->nbushings; ++i)
    sc_ode_bushing_apply(&w->bushings[i], kDt);
}

static void step(World *w, int quick) {
  if (quick)
    dWorldQuickStep(w->world, kDt);
  else
    dWorldStep(w->world, kDt);
}

static int finite_state(const World *w) {
  for (int i = 0; i < w->nbodies; ++i) {
    const dReal *p = dBodyGetPosition(w->bodies[i]);
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) return 0;
    if (fabs(p[2]) > 100.0) return 0;
  }
  return 1;
}

// The cost of one clock_gettime() pair as used below [ns].
static double clock_overhead(void) {
  double best = INFINITY;
  for (int r = 0; r < 5; ++r) {
    double sum = 0.0;
    for (int i = 0; i < 10000; ++i) {
      double a = now_ns(), b = now_ns();
      sum += b - a;
    }
    if (sum / 10000 < best) best = sum / 10000;
  }
  return best;
}

typedef struct Timing {
  double elements_ns, step_ns; // per step, best of the repeats
} Timing;

static Timing measure(Model model, int quick, long steps, long repeats,
                      double overhead) {
  Timing best = {INFINITY, INFINITY};
  for (long r = 0; r < repeats; ++r) {
    World w;
    build(&w, model);
    for (int i = 0; i < kWarmup; ++i) {
      apply_all(&w);
      step(&w, quick);
    }
    double te = 0.0, ts = 0.0;
    for (long i = 0; i < steps; ++i) {
      double t0 = now_ns();
      apply_all(&w);
      double t1 = now_ns();
      step(&w, quick);
      double t2 = now_ns();
      te += t1 - t0 - overhead;
      ts += t2 - t1 - overhead;
    }
    if (!finite_state(&w)) {
      fprintf(stderr, "ode_elements_bench: %s diverged\n", kModelName[model]);
      exit(1);
    }
    destroy(&w);
    te /= (double)steps;
    ts /= (double)steps;
    if (te < best.elements_ns) best.elements_ns = te;
    if (ts < best.step_ns) best.step_ns = ts;
  }
  return best;
}

static long parse_count(const char *arg, const char *what) {
  char *end = NULL;
  errno = 0;
  long n = strtol(arg, &end, 10);
  if (errno != 0 || end == arg || *end != '\0' || n < 1) {
    fprintf(stderr,
            "ode_elements_bench: %s must be a positive integer (got '%s')\n"
            "usage: ode_elements_bench [steps [repeats]]\n",
            what, arg);
    exit(2);
  }
  return n;
}

int main(int argc, char **argv) {
  long steps = kDefaultSteps, repeats = kDefaultRepeats;
  if (argc > 3) {
    fprintf(stderr, "usage: ode_elements_bench [steps [repeats]]\n");
    return 2;
  }
  if (argc > 1) steps = parse_count(argv[1], "steps");
  if (argc > 2) repeats = parse_count(argv[2], "repeats");
  dInitODE2(0);
  double overhead = clock_overhead();
  double t_start = now_ns();
  printf("ode_elements_bench: %ld steps after %d warm-up, best of %ld, dt = "
         "%g s; clock pair %.1f ns (subtracted)\n",
         steps, kWarmup, repeats, kDt, overhead);
  printf("ratio = SID elements / ODE step, per step\n\n");
  printf("%-13s %-15s %9s %12s %12s %12s\n", "model", "stepper", "bushings",
         "step [us]", "SID [us]", "SID / step");
  for (int m = 0; m < 3; ++m) {
    for (int quick = 0; quick < 2; ++quick) {
      Timing t = measure((Model)m, quick, steps, repeats, overhead);
      World w;
      build(&w, (Model)m);
      int nb = w.nbushings;
      destroy(&w);
      printf("%-13s %-15s %9d %12.2f %12.3f %11.1f%%\n", kModelName[m],
             quick ? "dWorldQuickStep" : "dWorldStep", nb, t.step_ns * 1e-3,
             t.elements_ns * 1e-3, 100.0 * t.elements_ns / t.step_ns);
      if (m == 0 && quick == 1)
        printf("%-13s %-15s %9s %12s %12.1f ns per bushing\n", "", "", "", "",
               t.elements_ns / nb);
    }
  }
  printf("\n%.2f s in all\n", (now_ns() - t_start) * 1e-9);
  dCloseODE();
  return 0;
}
