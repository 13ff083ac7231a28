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

static scModel *load(bool reduced, bool play) {
  scError err = {{0}};
  const scOverride ov[] = {
      {"gear_train.model", reduced ? "reduced" : "multibody"},
      {"final_drive.backlash", "0"}, {"gear1.backlash", "0"},
      {"gear2.backlash", "0"}};
  scModel *m = sc_model_load_urdf_set(kFile, NULL, ov, play ? 1 : 4, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

typedef struct Run {
  scModel *m;
  scSim *s;
  scSimInputs *in;
} Run;

static bool make(Run *r, bool reduced, bool play, const scScenario *sc) {
  scError err = {{0}};
  memset(r, 0, sizeof *r);
  r->m = load(reduced, play);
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

// The tolerance of figure k (0 mean, 1 RMS) of a channel, its reference
// figures ref[2]: 1 % of the figure (issue 13), the mean's 1 % of the RMS
// where that is larger (a mean that is a small offset on a larger
// fluctuation, the mounts' fore-aft channels at idle, is judged against
// the signal's size, as in tests/engine/reduced_engine_test.c).
static double tolerance(int k, const double ref[2]) {
  static const double kRel = 0.01; // [-]
  return kRel * (k == 0 ? fmax(fabs(ref[0]), ref[1]) : ref[1]);
}

// Both ways in lockstep; forces compared from window `first_force` on.
static void compare(bool play, int first_force) {
  scError err = {{0}};
  scScenario *sc = sc_scenario_load(kScenario, &err);
  ENSURE(sc);
  static Run rm, rr;
  ENSURE(make(&rm, false, play, sc) && make(&rr, true, play, sc));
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
  for (int w = first_force; w < kForceWindows; ++w)
    for (int c = 0; c < kChannels; ++c) {
      double na = (double)um.n_force[w], nb = (double)ur.n_force[w];
      double a[2] = {um.f[w][c] / na, sqrt(um.f2[w][c] / na)};
      double b[2] = {ur.f[w][c] / nb, sqrt(ur.f2[w][c] / nb)};
      for (int k = 0; k < 2; ++k) {
        double e = fabs(b[k] - a[k]) / tolerance(k, a);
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

// Without the meshes' play (final drive, 1st and 2nd: backlash 0): the
// whole startup, every window.
static void test_without_play(void) { compare(false, 0); }

// The file's play (0.3 deg at each mesh's output): parked in neutral the
// free output shaft and differential rattle in the final drive's play,
// driven by the block's shaking at idle, and that rattle is chaotic (a
// 1e-8 rad/s change of the rotors' rates at the settle's end moves the
// mounts' fore-aft RMS at idle by 1.9 % of itself, measured): the speeds
// over the whole startup, the forces once the clutch carries the drive
// (from 3.3 s, held on the flanks: the window from 3.5 s on).
static void test_with_play(void) { compare(true, 7); }

// A free housing h with two hinged bodies a and b (b's COM at b_origin,
// a_inner inside a's <link>: "" or a collision); `extra` is the rest of
// the file from line 7 (the element and what is tested with it). True
// when the sim refuses it with a message holding `expect` (NULL: when it
// builds).
static bool refused_with(const char *a_inner, const char *b_origin,
                         const char *extra, const char *expect) {
  char xml[4096];
  snprintf(xml, sizeof xml,
           "<robot name=\"r\" xmlns:sidcar=\"https://sidcar.dev/urdf\">\n"
           "<link name=\"h\"><inertial><mass value=\"10\"/><inertia "
           "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
           "izz=\"0.1\"/></inertial></link>\n"
           "<link name=\"a\"><inertial><mass value=\"1\"/><inertia "
           "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
           "izz=\"0.01\"/></inertial>%s</link>\n"
           "<joint name=\"ja\" type=\"continuous\"><parent link=\"h\"/>"
           "<child link=\"a\"/><axis xyz=\"0 1 0\"/></joint>\n"
           "<link name=\"b\"><inertial><origin xyz=\"%s\"/><mass "
           "value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" "
           "iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
           "<joint name=\"jb\" type=\"continuous\"><parent link=\"h\"/>"
           "<child link=\"b\"/><origin xyz=\"0.1 0 0\"/><axis "
           "xyz=\"0 1 0\"/></joint>\n%s\n</robot>\n", a_inner, b_origin,
           extra);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "r.urdf", NULL,
                                         NULL, &err);
  if (!m) {
    fprintf(stderr, "load: %s\n", err.message);
    return false;
  }
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  // expect NULL: it must build
  bool ok = expect ? !s && strstr(err.message, expect) != NULL : s != NULL;
  if (!ok) fprintf(stderr, "  got: %s\n", s ? "(built)" : err.message);
  sc_sim_destroy(s);
  sc_model_free(m);
  return ok;
}

static bool refused(const char *b_origin, const char *extra,
                    const char *expect) {
  return refused_with("", b_origin, extra, expect);
}

// What a run refuses with a message naming the file and line: a rotor off
// its own hinge's axis (its merged mass would stand where it is not), a
// gear with one gear among the rotors and one not; and the rotors without
// either build.
static void test_refused(void) {
  static const char *kEl =
      "<sidcar:rotors housing=\"h\" joints=\"ja\" model=\"reduced\"/>";
  ENSURE(refused("0 0 0.01", "<sidcar:rotors housing=\"h\" "
                 "joints=\"ja jb\" model=\"reduced\"/>",
                 "r.urdf:7: sidcar:rotors 'rotors': the centre of mass of "
                 "'b' is 0.01 m off the axis of 'jb'"));
  char both[512];
  snprintf(both, sizeof both, "%s<sidcar:gear name=\"g\" joint1=\"ja\" "
           "joint2=\"jb\" ratio=\"-0.5\"/>", kEl);
  ENSURE(refused("0 0 0", both, "r.urdf:7: gear 'g': one gear is a rotor"));
  // the same rotors with b balanced: built
  ENSURE(refused("0 0 0", kEl, NULL));
  // What a reduced rotor (a kinematic body placed from its angle) cannot
  // carry, each on its own line after the element (line 7): a brake on
  // its hinge (its motor would hold nothing), a drive on its hinge (no
  // hinge to turn), a collision shape (no contact could hold it).
  snprintf(both, sizeof both, "%s\n<sidcar:brake name=\"bk\" joint=\"ja\" "
           "torque_max=\"0.5\"/>", kEl);
  ENSURE(refused("0 0 0", both, "r.urdf:8: brake 'bk': on the joint 'ja' of "
                 "the reduced sidcar:rotors"));
  snprintf(both, sizeof both, "%s\n<sidcar:drive joint=\"ja\"/>", kEl);
  ENSURE(refused("0 0 0", both, "r.urdf:7: sidcar:rotors 'rotors': joint "
                 "'ja' is driven"));
  ENSURE(refused_with("<collision><geometry><sphere radius=\"0.05\"/>"
                      "</geometry></collision>", "0 0 0", kEl,
                      "r.urdf:7: sidcar:rotors 'rotors': link 'a' of the "
                      "rotor on 'ja' has a collision shape"));
  // More meshes or clutches than a train holds (SC_ROTORS_MAX, 16, each):
  // the 17th named, where it stands (line 7 + 17).
  static const char *kBoth = "<sidcar:rotors housing=\"h\" joints=\"ja jb\" "
                             "model=\"reduced\"/>";
  char many[8192];
  for (int kind = 0; kind < 2; ++kind) {
    int n = snprintf(many, sizeof many, "%s", kBoth);
    for (int i = 1; i <= 17; ++i)
      n += snprintf(many + n, sizeof many - (size_t)n,
                    kind ? "\n<sidcar:clutch name=\"k%d\" joint1=\"ja\" "
                           "joint2=\"jb\" mu=\"0.3\" clamp_force=\"1000\" "
                           "radius=\"0.1\"/>"
                         : "\n<sidcar:gear name=\"g%d\" joint1=\"ja\" "
                           "joint2=\"jb\" ratio=\"-0.5\"/>",
                    i);
    ENSURE(refused("0 0 0", many,
                   kind ? "r.urdf:24: clutch 'k17': more than 16 clutches"
                        : "r.urdf:24: gear 'g17': more than 16 gears mesh"));
  }
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_refused, filter);
  RUN_TEST(test_without_play, filter);
  RUN_TEST(test_with_play, filter);
  TEST_MAIN_END();
}
