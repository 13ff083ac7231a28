// The reduced engine (sidcar:engine model="reduced": pistons and con-rods
// as reduced coordinates of the crank angle) against the multibody one
// (the mechanism in ODE, the reference), issue 13: vehicles/powertrain.urdf
// run both ways in lockstep through engine_start (vehicles/engine_start.yaml)
// and 10 s of idle. Crank speed per 0.1 s window, and per 0.5 s window the
// mean, RMS and order-2 amplitude of every mount force channel.
// docs/engine.md ("The reduced engine") gives the figures this prints.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/sim.h"
#include "sidcar/sim_engine.h"
#include "sidcar/sim_kind.h"
#include "../test.h"

static const char *kFile = SIDCAR_SOURCE_DIR "/vehicles/powertrain.urdf";

static scModel *load(bool reduced) {
  scError err = {{0}};
  // The reference without the piston pins' post-step projection (the
  // file's default, issue 14 item 6): its position moves feed the block a
  // velocity no force explains, which moves the gearbox mount's fore-aft
  // mean by 1.8 % of its RMS (measured); the comparison is between the two
  // dynamics, the mechanism closed by ODE's ERP as before.
  const scOverride ov[] = {
      {"engine.model", reduced ? "reduced" : "multibody"},
      {"piston_pin1.project", "false"}, {"piston_pin2.project", "false"},
      {"piston_pin3.project", "false"}, {"piston_pin4.project", "false"}};
  scModel *m = sc_model_load_urdf_set(kFile, NULL, ov,
                                      (int)(sizeof ov / sizeof ov[0]), &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

static scSim *make(scModel *m) {
  scError err = {{0}};
  scSimOptions o = sc_sim_default_options();
  o.dt = 1e-4;
  scSim *s = sc_sim_create(m, &o, &err);
  if (s && sc_sim_settle(s, &err)) return s;
  fprintf(stderr, "%s\n", err.message);
  sc_sim_destroy(s);
  return NULL;
}

enum { kMounts = 4, kChannels = 6 * kMounts };
static const double kSpeedWindow = 0.1, kMountWindow = 0.5; // [s]
static const double kStart = 2.5, kIdle = 10.0;             // [s]
enum { kSpeedWindows = 125, kMountWindows = 25 };           // 12.5 s

// Sums over one window of one run.
typedef struct Sums {
  double omega[kSpeedWindows];           // crank speed [rad/s]
  double f[kMountWindows][kChannels];    // channel force [N or N m]
  double f2[kMountWindows][kChannels];   // its square
  double fc[kMountWindows][kChannels];   // f cos(2 theta)
  double fs[kMountWindows][kChannels];   // f sin(2 theta)
  double ec[kMountWindows], es[kMountWindows]; // cos, sin(2 theta)
  long n_speed[kSpeedWindows], n_mount[kMountWindows];
} Sums;

static void add(const scSim *s, Sums *u) {
  double t = sc_sim_time(s) - 0.5 * sc_sim_options(s)->dt; // the step's
  int ws = (int)(t / kSpeedWindow), wm = (int)(t / kMountWindow);
  const scSimEngineInfo *in = sc_sim_engine_info(s, 0);
  if (ws < kSpeedWindows) u->omega[ws] += in->omega, u->n_speed[ws]++;
  if (wm >= kMountWindows) return;
  double ec = cos(2.0 * in->theta), es = sin(2.0 * in->theta);
  u->ec[wm] += ec;
  u->es[wm] += es;
  u->n_mount[wm]++;
  for (int b = 0; b < kMounts; ++b)
    for (int c = 0; c < 6; ++c) {
      double f = sc_sim_bushing(s, b)->channel[c].total;
      u->f[wm][6 * b + c] += f;
      u->f2[wm][6 * b + c] += f * f;
      u->fc[wm][6 * b + c] += f * ec;
      u->fs[wm][6 * b + c] += f * es;
    }
}

// engine_start's inputs (starter 0.1-0.8 s, fuel from 0.3 s), then idle.
static bool step(scSim *s) {
  scError err = {{0}};
  double t = sc_sim_time(s);
  sc_sim_set_input(s, sc_sim_input_id(s, "starter"), t >= 0.1 && t < 0.8);
  sc_sim_set_input(s, sc_sim_input_id(s, "fuel"), t >= 0.3);
  if (sc_sim_step(s, &err)) return true;
  fprintf(stderr, "%s\n", err.message);
  return false;
}

// Mean, RMS and the order-2 amplitude 2 |mean((f - mean) e^(-2 i theta))|
// of channel c in window w.
static void stats(const Sums *u, int w, int c, double *mean, double *rms,
                  double *o2) {
  double n = (double)u->n_mount[w];
  *mean = u->f[w][c] / n;
  *rms = sqrt(u->f2[w][c] / n);
  *o2 = 2.0 * hypot(u->fc[w][c] / n - *mean * u->ec[w] / n,
                    u->fs[w][c] / n - *mean * u->es[w] / n);
}

// The tolerance of figure k (0 mean, 1 RMS, 2 order 2) of channel c
// (0..2 forces [N], 3..5 moments [N m] of a mount), its reference figures
// ref[3]: 1 % of the figure; for the mean 1 % of the RMS where that is
// larger (a mean that is a small offset on a larger fluctuation, ~0, is
// judged against the signal's size, not its own); and never below the
// reference's own resolution, kFloor: the multibody mechanism's loop
// closure error at idle, 8.5e-6 m (docs/engine.md, acceptance 1), shifts
// the lines of action of the ~100 N reciprocating forces by as much, so
// its moments are not known better than 1e-3 N m (the mounts' tiny
// rotational channels, rz about 5e-3 N m, sit at that level); its forces
// are resolved far better and get no floor.
static double tolerance(int k, int c, const double ref[3]) {
  static const double kRel = 0.01, kFloor = 1e-3; // [-], [N m]
  double t = kRel * (k == 0 ? fmax(fabs(ref[0]), ref[1]) : fabs(ref[k]));
  return c % 6 >= 3 ? fmax(t, kFloor) : t;
}

static void test_equivalence(void) {
  scModel *mm = load(false), *mr = load(true);
  ENSURE(mm && mr);
  ENSURE(!mm->engine[0].reduced && mr->engine[0].reduced);
  scSim *sm = make(mm), *sr = make(mr);
  ENSURE(sm && sr);
  static Sums um, ur;
  memset(&um, 0, sizeof um);
  memset(&ur, 0, sizeof ur);
  long n = llround((kStart + kIdle) / 1e-4);
  for (long k = 0; k < n; ++k) {
    ENSURE(step(sm) && step(sr));
    add(sm, &um);
    add(sr, &ur);
  }
  double worst_speed = 0.0;
  int worst_speed_w = 0;
  for (int w = 0; w < kSpeedWindows; ++w) {
    double a = um.omega[w] / (double)um.n_speed[w];
    double b = ur.omega[w] / (double)ur.n_speed[w];
    // 0.1 % of the speed (issue 13); below 1 rad/s (at rest, before the
    // starter engages at 0.1 s) 1e-3 rad/s: a crank that has not moved
    double e = fabs(b - a) / fmax(fabs(a), 1.0);
    if (e > worst_speed) worst_speed = e, worst_speed_w = w;
  }
  printf("  crank speed per 0.1 s: worst %.2e (window at %.1f s)\n",
         worst_speed, worst_speed_w * kSpeedWindow);
  // Each figure's error against its tolerance (tolerance()): the worst.
  double worst[3] = {0, 0, 0};
  int worst_c[3] = {0, 0, 0}, worst_w[3] = {0, 0, 0};
  for (int w = 0; w < kMountWindows; ++w)
    for (int c = 0; c < kChannels; ++c) {
      double a[3], b[3];
      stats(&um, w, c, &a[0], &a[1], &a[2]);
      stats(&ur, w, c, &b[0], &b[1], &b[2]);
      for (int k = 0; k < 3; ++k) {
        double e = fabs(b[k] - a[k]) / tolerance(k, c, a);
        if (getenv("SIDCAR_TEST_VERBOSE"))
          printf("  %4.1f s %-16s %d %d: %12.5f %12.5f  %.2f\n",
                 w * kMountWindow, mm->bushing[c / 6].name, c % 6, k, a[k],
                 b[k], e);
        if (e > worst[k]) worst[k] = e, worst_c[k] = c, worst_w[k] = w;
      }
    }
  static const char *const what[3] = {"mean", "RMS", "order 2"};
  for (int k = 0; k < 3; ++k)
    printf("  mount forces per 0.5 s, %s: worst %.2f of its tolerance "
           "(%s channel %d, window at %.1f s)\n", what[k], worst[k],
           mm->bushing[worst_c[k] / 6].name, worst_c[k] % 6,
           worst_w[k] * kMountWindow);
  ENSURE(worst_speed <= 1e-3);
  for (int k = 0; k < 3; ++k) ENSURE(worst[k] <= 1.0);
  sc_sim_destroy(sm);
  sc_sim_destroy(sr);
  sc_model_free(mm);
  sc_model_free(mr);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_equivalence, filter);
  TEST_MAIN_END();
}
