// The reduced rotors (sidcar:rotors model="reduced": the powertrain's
// rotors as the rotors' own 1-D torsional solve, src/sim/rotors.c) against
// the multibody ones (ODE hinges, gear and clutch joints: the reference),
// issue 13: vehicles/global_car.urdf run both ways in lockstep through
// startup_flat's first 6 s (engine start, idle in neutral, clutch down,
// 1st gear at 2.6 s, the clutch's engagement while the car pulls away and
// its lock-up at 4.2-4.3 s, the tip-in at 5 s). Crank and wheel speeds
// per 0.1 s window; per 0.5 s window the mean and RMS of every mount force
// channel and of the two half-shaft torques. docs/driveline.md ("Reduced
// rotors") gives the figures this prints.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_engine.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/sim_kind.h"
#include "../test.h"

static const char *kFile = SIDCAR_SOURCE_DIR "/vehicles/global_car.urdf";
static const char *kScenario = SIDCAR_SOURCE_DIR "/vehicles/startup_flat.yaml";

static scModel *load(bool reduced) {
  scError err = {{0}};
  const scOverride ov = {"gear_train.model", reduced ? "reduced" : "multibody"};
  scModel *m = sc_model_load_urdf_set(kFile, NULL, &ov, 1, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

typedef struct Run {
  scModel *m;
  scSim *s;
  scSimInputs *in;
} Run;

static bool make(Run *r, bool reduced, const scScenario *sc) {
  scError err = {{0}};
  memset(r, 0, sizeof *r);
  r->m = load(reduced);
  if (!r->m) return false;
  scSimOptions o = sc_sim_default_options();
  o.dt = 1e-4;
  r->s = sc_sim_create(r->m, &o, &err);
  r->in = r->s ? sc_sim_inputs_create(r->s, sc, &err) : NULL;
  if (r->in) sc_sim_inputs_apply(r->in, r->s, 0.0);
  if (r->in && sc_sim_settle(r->s, &err)) return true;
  fprintf(stderr, "%s\n", err.message);
  return false;
}

static void drop(Run *r) {
  sc_sim_inputs_free(r->in);
  sc_sim_destroy(r->s);
  sc_model_free(r->m);
}

enum { kMounts = 4, kShafts = 2, kWheels = 4,
       kChannels = 6 * kMounts + kShafts };
static const double kSpeedWindow = 0.1, kForceWindow = 0.5; // [s]
static const double kDuration = 6.0;                        // [s]
enum { kSpeedWindows = 60, kForceWindows = 12 };

static const char *const kMountName[kMounts] = {
    "mount_engine", "mount_gearbox", "mount_front", "mount_torque_rod"};
static const char *const kShaftName[kShafts] = {"halfshaft_l", "halfshaft_r"};
static const char *const kWheelProbe[kWheels] = {
    "tire_fl.wheel_speed[rad/s]", "tire_fr.wheel_speed[rad/s]",
    "tire_rl.wheel_speed[rad/s]", "tire_rr.wheel_speed[rad/s]"};

// What one run sums over its windows.
typedef struct Sums {
  double crank[kSpeedWindows];              // crank speed [rad/s]
  double wheel[kSpeedWindows][kWheels];     // wheel speeds [rad/s]
  double f[kForceWindows][kChannels];       // force [N, N m]
  double f2[kForceWindows][kChannels];      // its square
  long n_speed[kSpeedWindows], n_force[kForceWindows];
} Sums;

typedef struct Sources {
  int bushing[kMounts], shaft[kShafts];
  const double *wheel[kWheels];
} Sources;

static bool find_sources(const scSim *s, Sources *src) {
  const scModel *m = sc_sim_model(s);
  for (int i = 0; i < kMounts; ++i) {
    src->bushing[i] = -1;
    for (int b = 0; b < m->nbushing; ++b)
      if (strcmp(m->bushing[b].name, kMountName[i]) == 0) src->bushing[i] = b;
    if (src->bushing[i] < 0) return false;
  }
  for (int i = 0; i < kShafts; ++i)
    if ((src->shaft[i] = sc_sim_shaft_index(s, kShaftName[i])) < 0)
      return false;
  for (int i = 0; i < kWheels; ++i) {
    src->wheel[i] = NULL;
    for (int p = 0; p < sc_sim_probe_count(s); ++p)
      if (strcmp(sc_sim_probe_name(s, p), kWheelProbe[i]) == 0)
        src->wheel[i] = sc_sim_probe_source(s, p);
    if (!src->wheel[i]) return false;
  }
  return true;
}

static void add(const scSim *s, const Sources *src, Sums *u) {
  double t = sc_sim_time(s) - 0.5 * sc_sim_options(s)->dt; // the step's
  int ws = (int)(t / kSpeedWindow), wf = (int)(t / kForceWindow);
  if (ws < kSpeedWindows) {
    u->crank[ws] += sc_sim_engine_info(s, 0)->omega;
    for (int i = 0; i < kWheels; ++i) u->wheel[ws][i] += *src->wheel[i];
    u->n_speed[ws]++;
  }
  if (wf >= kForceWindows) return;
  u->n_force[wf]++;
  for (int c = 0; c < kChannels; ++c) {
    double f = c < 6 * kMounts
                   ? sc_sim_bushing(s, src->bushing[c / 6])->channel[c % 6].total
                   : sc_sim_shaft(s, src->shaft[c - 6 * kMounts])->channel.total;
    u->f[wf][c] += f;
    u->f2[wf][c] += f * f;
  }
}

static bool step(Run *r) {
  scError err = {{0}};
  sc_sim_inputs_apply(r->in, r->s, sc_sim_time(r->s));
  if (sc_sim_step(r->s, &err)) return true;
  fprintf(stderr, "%s\n", err.message);
  return false;
}

static const char *channel_name(int c, char *buf, size_t n) {
  if (c < 6 * kMounts)
    snprintf(buf, n, "%s %d", kMountName[c / 6], c % 6);
  else
    snprintf(buf, n, "%s", kShaftName[c - 6 * kMounts]);
  return buf;
}

// The tolerance of figure k (0 mean, 1 RMS) of channel c, its reference
// figures ref[2]: 1 % of the figure, the mean's 1 % of the RMS where that
// is larger (a mean that is a small offset on a larger fluctuation, the
// mounts' fore-aft channels at idle, is judged against the signal's
// size, as in tests/engine/reduced_engine_test.c). A half-shaft's never
// below 1 % of its full load in 1st, 132 N m x 3.455 x 4.06 / 2 = 926 N m:
// parked in neutral (0-3 s) the shafts carry only the rattle of the free
// output shaft and differential in the final drive's 0.3 deg of play
// (0.2-2.4 N m RMS), which is chaotic: the reference against itself with
// a 1e-9 heavier block differs there by up to 41 of the plain 1 %
// (measured, docs/driveline.md), while the drive torque from 3 s on,
// 100-600 N m, is held to its 1 %. The mounts' moment channels (rx, ry,
// rz: mN m at idle) never below 1e-3 N m: the reference's rotors hang on
// ODE hinges softened by the world CFM (1e-5), so under the ~300 N of
// their weight and the idle's shaking their axes sit CFM lambda dt / ERP
// ~ 1e-6 m off (more in the rattle's impacts), and the lines of action of
// those forces with them: the reference does not resolve the mounts'
// moments better than a few 1e-4 N m; the forces get no floor.
static double tolerance(int k, int c, const double ref[2]) {
  static const double kRel = 0.01;               // [-]
  static const double kShaftFloor = 0.01 * 926.0; // [N m]
  static const double kMomentFloor = 1e-3;       // [N m]
  double t = kRel * (k == 0 ? fmax(fabs(ref[0]), ref[1]) : ref[1]);
  if (c >= 6 * kMounts) return fmax(t, kShaftFloor);
  return c % 6 >= 3 ? fmax(t, kMomentFloor) : t;
}

static void test_equivalence(void) {
  scError err = {{0}};
  scScenario *sc = sc_scenario_load(kScenario, &err);
  ENSURE(sc);
  static Run rm, rr;
  ENSURE(make(&rm, false, sc) && make(&rr, true, sc));
  ENSURE(!rm.m->rotors[0].reduced && rr.m->rotors[0].reduced);
  Sources sm, sr;
  ENSURE(find_sources(rm.s, &sm) && find_sources(rr.s, &sr));
  static Sums um, ur;
  memset(&um, 0, sizeof um);
  memset(&ur, 0, sizeof ur);
  long n = llround(kDuration / 1e-4);
  for (long k = 0; k < n; ++k) {
    ENSURE(step(&rm) && step(&rr));
    add(rm.s, &sm, &um);
    add(rr.s, &sr, &ur);
  }
  bool verbose = getenv("SIDCAR_TEST_VERBOSE") != NULL;
  // Speeds: 0.1 % (issue 13), below 1 rad/s (at rest: the crank before
  // the starter, the wheels before the pull-away) 1e-3 rad/s.
  double worst_crank = 0.0, worst_wheel = 0.0;
  int wc = 0, ww = 0, wwi = 0;
  for (int w = 0; w < kSpeedWindows; ++w) {
    double nm = (double)um.n_speed[w], nr = (double)ur.n_speed[w];
    double a = um.crank[w] / nm, b = ur.crank[w] / nr;
    double e = fabs(b - a) / fmax(fabs(a), 1.0);
    if (e > worst_crank) worst_crank = e, wc = w;
    for (int i = 0; i < kWheels; ++i) {
      double x = um.wheel[w][i] / nm, y = ur.wheel[w][i] / nr;
      double f = fabs(y - x) / fmax(fabs(x), 1.0);
      if (verbose && i == 0)
        printf("  %4.1f s crank %10.4f %10.4f  wheel_fl %10.5f %10.5f\n",
               w * kSpeedWindow, a, b, x, y);
      if (f > worst_wheel) worst_wheel = f, ww = w, wwi = i;
    }
  }
  printf("  crank speed per 0.1 s: worst %.2e (window at %.1f s)\n",
         worst_crank, wc * kSpeedWindow);
  printf("  wheel speeds per 0.1 s: worst %.2e (%s, window at %.1f s)\n",
         worst_wheel, kWheelProbe[wwi], ww * kSpeedWindow);
  double worst[2] = {0, 0};
  int worst_c[2] = {0, 0}, worst_w[2] = {0, 0};
  for (int w = 0; w < kForceWindows; ++w)
    for (int c = 0; c < kChannels; ++c) {
      double na = (double)um.n_force[w], nb = (double)ur.n_force[w];
      double a[2] = {um.f[w][c] / na, sqrt(um.f2[w][c] / na)};
      double b[2] = {ur.f[w][c] / nb, sqrt(ur.f2[w][c] / nb)};
      for (int k = 0; k < 2; ++k) {
        double e = fabs(b[k] - a[k]) / tolerance(k, c, a);
        char buf[64];
        if (verbose)
          printf("  %4.1f s %-20s %s: %12.5f %12.5f  %.2f\n", w * kForceWindow,
                 channel_name(c, buf, sizeof buf), k ? "rms " : "mean", a[k],
                 b[k], e);
        if (e > worst[k]) worst[k] = e, worst_c[k] = c, worst_w[k] = w;
      }
    }
  static const char *const what[2] = {"mean", "RMS"};
  for (int k = 0; k < 2; ++k) {
    char buf[64];
    printf("  forces per 0.5 s, %s: worst %.2f of its tolerance (%s, window "
           "at %.1f s)\n", what[k], worst[k],
           channel_name(worst_c[k], buf, sizeof buf),
           worst_w[k] * kForceWindow);
  }
  ENSURE(worst_crank <= 1e-3);
  ENSURE(worst_wheel <= 1e-3);
  for (int k = 0; k < 2; ++k) ENSURE(worst[k] <= 1.0);
  drop(&rm);
  drop(&rr);
  sc_scenario_free(sc);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_equivalence, filter);
  TEST_MAIN_END();
}
