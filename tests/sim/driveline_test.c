// vehicles/driveline.urdf, the SID paper's driveline model (section 4.2)
// with a centrifugal pendulum absorber on the flywheel: the absorber
// follows its order, the 2nd order at the gearbox input follows the
// model's harmonic response speed by speed with and without it, the
// shuffle frequency is the model's, and SID's moving average keeps y
// bounded in a fast run-up. Every expected number is derived here from
// the model's own parameters (docs/driveline.md explains each).
//
// With SIDCAR_DRIVELINE_DATA=DIR set, the order-2 amplitudes at the held
// speeds go to DIR/driveline_order2.dat (tools/plot_driveline.sh draws
// them).
#include <stdio.h>
#include <stdlib.h>

#include "sidcar/pose.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/sim_kind.h"
#include "../test.h"
// After ODE's headers: its dMass has a member named I.
#include <complex.h>

static const char *kUrdf = SIDCAR_SOURCE_DIR "/vehicles/driveline.urdf";
static const char *kRunup = SIDCAR_SOURCE_DIR "/vehicles/driveline_runup.yaml";
static const char *kStartup =
    SIDCAR_SOURCE_DIR "/vehicles/driveline_startup.yaml";

// ---------------------------------------------------------------------------
// Model variants: the file's text with edits.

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

// Replaces every `from` with `to` (frees text); *count gets the number.
static char *replace_all(char *text, const char *from, const char *to,
                         int *count) {
  size_t lf = strlen(from), lt = strlen(to), n = 0;
  for (const char *p = strstr(text, from); p; p = strstr(p + lf, from)) ++n;
  char *out = malloc(strlen(text) + n * (lt + 1) + 1), *o = out;
  const char *p = text;
  for (const char *q = strstr(p, from); q; q = strstr(p, from)) {
    memcpy(o, p, (size_t)(q - p));
    o += q - p;
    memcpy(o, to, lt);
    o += lt;
    p = q + lf;
  }
  strcpy(o, p);
  free(text);
  if (count) *count = (int)n;
  return out;
}

// Removes the element that starts with `start` up to and including "/>".
static char *remove_element(char *text, const char *start) {
  char *p = strstr(text, start);
  if (!p) return text;
  char *e = strstr(p, "/>");
  if (e) memmove(p, e + 2, strlen(e + 2) + 1);
  return text;
}

enum { kAbsorber = 0, kLocked = 1, kNoMovingAverage = 2, kDrivenCarrier = 3 };

static scModel *load_variant(int variant) {
  char *t = read_text(kUrdf);
  if (!t) return NULL;
  int n = 0;
  if (variant == kLocked) { // the pendulums welded to the flywheel
    for (int i = 1; i <= 4; ++i) {
      char from[64], to[64];
      snprintf(from, sizeof from, "name=\"cpva_pivot_%d\" type=\"continuous\"", i);
      snprintf(to, sizeof to, "name=\"cpva_pivot_%d\" type=\"fixed\"", i);
      int c = 0;
      t = replace_all(t, from, to, &c);
      n += c;
    }
    if (n != 4) fprintf(stderr, "driveline.urdf: %d pendulum pivots\n", n);

  } else if (variant == kNoMovingAverage) {
    t = replace_all(t, "omega2=\"8\"", "omega2=\"0\"", &n);
  } else if (variant == kDrivenCarrier) { // the crank driven at a set speed
    t = remove_element(t, "<sidcar:crank_torque");
    t = replace_all(t, "</robot>",
                    "<sidcar:drive joint=\"crank_bearing\"/>\n</robot>", &n);
  }
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(t, strlen(t), kUrdf,
                                         SIDCAR_SOURCE_DIR "/vehicles", NULL,
                                         &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  free(t);
  return m;
}

// ---------------------------------------------------------------------------
// Runs driven by the scenario files.

typedef struct Run {
  scModel *m;
  scSim *s;
  scScenario *sc;
  scSimInputs *in;  // the scenario bound to the sim (sidcar/sim_inputs.h)
  const double *angle, *rpm; // engine probes
} Run;

static const double *probe(const scSim *s, const char *name) {
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), name) == 0)
      return sc_sim_probe_source(s, i);
  return NULL;
}

static void run_free(Run *r) {
  sc_sim_inputs_free(r->in);
  sc_sim_destroy(r->s);
  sc_model_free(r->m);
  sc_scenario_free(r->sc);
  memset(r, 0, sizeof *r);
}

static bool run_start(Run *r, int variant, const char *scenario) {
  memset(r, 0, sizeof *r);
  scError err = {{0}};
  r->m = load_variant(variant);
  r->sc = sc_scenario_load(scenario, &err);
  if (!r->m || !r->sc) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  scSimOptions o = sc_sim_default_options();
  if (r->sc->dt > 0) o.dt = r->sc->dt;
  if (r->sc->erp > 0) o.erp = r->sc->erp;
  r->s = sc_sim_create(r->m, &o, &err);
  r->in = r->s ? sc_sim_inputs_create(r->s, r->sc, &err) : NULL;
  if (r->in) sc_sim_inputs_apply(r->in, r->s, 0.0);
  if (!r->in || !sc_sim_settle(r->s, &err) ||
      !sc_sim_inputs_spin(r->in, r->s, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  r->angle = probe(r->s, "engine.angle[rad]");
  r->rpm = probe(r->s, "engine.speed[rpm]");
  return r->angle && r->rpm;
}

// The scenario's inputs at t, then one step.
static bool run_step(Run *r) {
  sc_sim_inputs_apply(r->in, r->s, sc_sim_time(r->s));
  scError err = {{0}};
  if (!sc_sim_step(r->s, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  return true;
}

static long run_steps(const Run *r) {
  return (long)llround(r->sc->duration / sc_sim_default_options().dt);
}

static const scChannel *sid_channel(const scSim *s, const char *name) {
  const scForceRegistry *f = sc_sim_forces(s);
  for (int i = 0; i < sc_force_registry_count(f); ++i)
    if (strcmp(sc_force_registry_name(f, i), name) == 0)
      return sc_force_registry_channel(f, i, 0);
  return NULL;
}

static int sid_index(const scModel *m, const char *name) {
  for (int i = 0; i < m->nsid; ++i)
    if (strcmp(m->sid[i].name, name) == 0) return i;
  return -1;
}

// ---------------------------------------------------------------------------
// The model's numbers, for the estimates.

static double body_izz(const scModel *m, const char *link) {
  return m->body[m->link[sc_model_link_index(m, link)].body].inertia[5];
}

typedef struct Numbers {
  double j_rotor;      // crank + flywheel, without the pendulums [kg m^2]
  int npend;
  double mp, ic, R, L; // one pendulum: mass, own inertia, pivot radius, COM
  double cp;           // its pivot's viscous damping [N m s/rad]
  double j_g;          // gearbox input + output and differential, at the
                       // crank [kg m^2]
  double rr;           // crank-to-wheel ratio (wheel rate / crank rate)
  double jw, jv;       // one wheel, one vehicle flywheel [kg m^2]
  double kc, lc;       // clutch damper k [N m/rad], loss
  double kh, lh, kt, lt, ct; // half-shaft, tire (k, loss) and tire damping
  double gas2, mosc, rcrank; // crank_torque
} Numbers;

static Numbers numbers(const scModel *m) {
  Numbers n;
  memset(&n, 0, sizeof n);
  n.j_rotor = body_izz(m, "crank");
  scPose *zero = calloc((size_t)m->nlink, sizeof *zero);
  sc_model_link_poses_zero(m, zero);
  for (int j = 0; j < m->njoint; ++j) {
    if (strncmp(m->joint[j].name, "cpva_pivot_", 11) != 0) continue;
    const scLink *pl = &m->link[m->joint[j].child];
    n.npend++;
    n.mp = pl->mass;
    n.ic = pl->inertia[5];
    const double *pv = m->joint[j].origin.p;
    n.R = hypot(pv[0], pv[1]);
    n.L = hypot(pl->inertial.p[0], pl->inertial.p[1]);
    n.cp = m->joint[j].damping;
  }
  free(zero);
  double r1 = m->gear[0].ratio, r2 = m->gear[1].ratio;
  n.rr = r1 * r2;
  n.j_g = body_izz(m, "gearbox_input") + body_izz(m, "gearbox_output") * r1 * r1 +
          body_izz(m, "differential") * n.rr * n.rr;
  n.jw = body_izz(m, "wheel_l");
  n.jv = body_izz(m, "vehicle_l");
  const scJointSid *c = &m->sid[sid_index(m, "clutch_damper")];
  const scJointSid *h = &m->sid[sid_index(m, "halfshaft_l")];
  const scJointSid *t = &m->sid[sid_index(m, "tire_l")];
  n.kc = c->params.curve.k;
  n.lc = c->params.loss;
  n.kh = h->params.curve.k;
  n.lh = h->params.loss;
  n.kt = t->params.curve.k;
  n.lt = t->params.loss;
  n.ct = m->joint[sc_model_joint_index(m, "tire_l")].damping;
  n.gas2 = m->crank_torque[0].gas_order2;
  n.mosc = m->crank_torque[0].osc_mass;
  n.rcrank = m->crank_torque[0].crank_radius;
  return n;
}

// One pendulum: a = I_c + m L^2 about its pivot, its order n.
static double pend_a(const Numbers *n) { return n->ic + n->mp * n->L * n->L; }
static double pend_order(const Numbers *n) {
  return sqrt(n->mp * n->R * n->L / pend_a(n));
}
// Locked inertia of one pendulum about the axis.
static double pend_j0(const Numbers *n) {
  return n->ic + n->mp * (n->R + n->L) * (n->R + n->L);
}

// Order-2 excitation amplitude at crank rate W for mean torque tm [N m].
static double order2_torque(const Numbers *n, double tm, double W) {
  return n->gas2 * tm - 2.0 * n->mosc * n->rcrank * n->rcrank * W * W;
}

// ---------------------------------------------------------------------------
// Order tracking: the order-2 amplitude of x over windows of 8 crank
// revolutions (Hann window in crank angle, half overlapping).

typedef struct Series {
  double *a, *x, *rpm;
  long n, cap;
} Series;

static void series_push(Series *s, double a, double x, double rpm) {
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 4096;
    s->a = realloc(s->a, (size_t)s->cap * sizeof(double));
    s->x = realloc(s->x, (size_t)s->cap * sizeof(double));
    s->rpm = realloc(s->rpm, (size_t)s->cap * sizeof(double));
  }
  s->a[s->n] = a;
  s->x[s->n] = x;
  s->rpm[s->n] = rpm;
  s->n++;
}

static void series_free(Series *s) {
  free(s->a);
  free(s->x);
  free(s->rpm);
}

// Fills rpm[] and amp[] (at most cap windows); returns the count.
static int order_track(const Series *s, double order, double *rpm,
                       double *amp, int cap) {
  int nw = 0;
  const double span = 8 * 2.0 * M_PI;
  long i0 = 1;
  while (nw < cap) {
    long j = i0;
    while (j < s->n - 1 && s->a[j] < s->a[i0] + span) ++j;
    if (j >= s->n - 1) break;
    double re = 0, im = 0, ws = 0, rs = 0;
    for (long k = i0; k < j; ++k) {
      double da = 0.5 * (s->a[k + 1] - s->a[k - 1]);
      double w = 0.5 - 0.5 * cos(2.0 * M_PI * (s->a[k] - s->a[i0]) / span);
      re += s->x[k] * w * cos(order * s->a[k]) * da;
      im -= s->x[k] * w * sin(order * s->a[k]) * da;
      ws += w * da;
      rs += s->rpm[k];
    }
    rpm[nw] = rs / (double)(j - i0);
    amp[nw] = 2.0 * hypot(re, im) / ws;
    ++nw;
    i0 = (i0 + j) / 2;
  }
  return nw;
}

// ---------------------------------------------------------------------------
// 1. The absorber follows the order: the crank turned at a set speed, the
// pendulum's small oscillation is at n x the speed, n from the model's
// pendulum (sqrt(R L / (L^2 + rho^2)), designed for 2).

// The driveline scenarios' ERP (their pendulum pivots need more than
// ODE's 0.2: docs/driveline.md).
static double scenario_erp(void) {
  scScenario *sc = sc_scenario_load(kRunup, NULL);
  double erp = sc ? sc->erp : 0.0;
  sc_scenario_free(sc);
  return erp;
}

static double rot_z(const scSim *s, int link) {
  scPose p = sc_sim_link_pose(s, link);
  return 2.0 * atan2(p.q[3], p.q[0]);
}

// Turns every pendulum about its pivot to the swing angle phi [rad]
// (relative to the flywheel; 0 is its centrifugal equilibrium).
static void set_pendulums(scSim *s, double phi) {
  const scModel *m = sc_sim_model(s);
  for (int j = 0; j < m->njoint; ++j) {
    if (strncmp(m->joint[j].name, "cpva_pivot_", 11) != 0) continue;
    dJointID h = sc_sim_joint(s, j);
    if (!h) continue; // locked: welded
    dBodyID b = dJointGetBody(h, 0); // the pendulum (the joint's child)
    dVector3 p, ax;
    dJointGetHingeAnchor(h, p);
    dJointGetHingeAxis(h, ax);
    dMatrix3 R, Rb;
    dRFromAxisAndAngle(R, ax[0], ax[1], ax[2], phi - dJointGetHingeAngle(h));
    const dReal *c = dBodyGetPosition(b), *R0 = dBodyGetRotation(b);
    double d[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]}, nc[3];
    for (int i = 0; i < 3; ++i) {
      nc[i] = p[i];
      for (int k = 0; k < 3; ++k) nc[i] += R[4 * i + k] * d[k];
    }
    dMultiply0_333(Rb, R, R0);
    dBodySetPosition(b, nc[0], nc[1], nc[2]);
    dBodySetRotation(b, Rb);
  }
}

// The pendulum's frequency error as the step realises it (test 1 measures
// it at these speeds; test 2 uses it as the pendulum's tuning).
static const double kTuneRpm[4] = {1000, 2000, 3000, 4000};
static double tune_err[4];
static bool tune_measured;

static void test_absorber_follows_the_order(void) {
  scModel *m0 = load_variant(kAbsorber);
  ENSURE(m0);
  Numbers n = numbers(m0);
  sc_model_free(m0);
  double ord = pend_order(&n);
  printf("  pendulum: R %.4f m, L %.4f m, rho %.4f m: order %.4f\n", n.R, n.L,
         sqrt(n.ic / n.mp), ord);
  ENSURE_NEAR(ord, 2.0, 1e-3); // tuned to the 4-cylinder's firing order
  const double *rpms = kTuneRpm;
  for (int k = 0; k < 4; ++k) {
    scModel *m = load_variant(kDrivenCarrier);
    ENSURE(m);
    scSimOptions o = sc_sim_default_options();
    o.erp = scenario_erp(); // the run-up's, as test 2 runs
    scError err = {{0}};
    scSim *s = sc_sim_create(m, &o, &err);
    if (!s) fprintf(stderr, "%s\n", err.message);
    ENSURE(s);
    int lf = sc_model_link_index(m, "flywheel"), lp = sc_model_link_index(m, "pendulum_1");
    int drive = sc_sim_input_id(s, "drive.crank_bearing");
    ENSURE(drive >= 0);
    // Run up over T, give the pendulums a swing of 0.02 rad and hold for
    // 1.5 s: the swing decays at c / (2 a) = 2 1/s (to 2e-3 rad over the
    // last 0.4 s, where its frequency is taken).
    const double W = rpms[k] * M_PI / 30.0, T = 0.5, dt = o.dt, hold = 1.5;
    enum { kWin = 4000 };
    static double win[kWin];
    long nwin = 0;
    for (long i = 0; i < (long)((T + hold) / dt); ++i) {
      double t = i * dt;
      double pos = t < T ? 0.5 * W * t * t / T : W * (t - 0.5 * T);
      double rate = t < T ? W * t / T : W;
      sc_sim_set_input(s, drive, pos);
      sc_sim_set_input(s, drive + 1, rate);
      ENSURE(sc_sim_step(s, &err));
      if (i == (long)(T / dt)) set_pendulums(s, 0.02);
      double rel = rot_z(s, lp) - rot_z(s, lf);
      rel -= 2.0 * M_PI * floor((rel + M_PI) / (2.0 * M_PI));
      if (t + dt > T + hold - 0.4 && nwin < kWin) win[nwin++] = rel;
    }
    // Upward crossings of the swing about its mean over the last 0.4 s.
    double mean = 0.0, phi_max = 0.0, t_first = -1, t_last = -1;
    for (long i = 0; i < nwin; ++i) mean += win[i] / (double)nwin;
    int crossings = 0;
    for (long i = 1; i < nwin; ++i) {
      double p0 = win[i - 1] - mean, p1 = win[i] - mean;
      phi_max = fmax(phi_max, fabs(p1));
      if (p0 < 0.0 && p1 >= 0.0) {
        double tc = (i - p1 / (p1 - p0)) * dt;
        if (t_first < 0) t_first = tc;
        t_last = tc;
        ++crossings;
      }
    }
    double f = (crossings - 1) / (t_last - t_first);
    double expect = ord * W / (2.0 * M_PI);
    printf("  %4.0f rpm: pendulum %.3f Hz (swing %.4f rad), n x speed "
           "%.3f Hz: %+.3f%%\n", rpms[k], f, phi_max, expect,
           100.0 * (f / expect - 1.0));
    ENSURE(crossings >= 10);
    ENSURE(phi_max < 0.1); // a small oscillation
    ENSURE_REL(f, expect, 0.02);
    tune_err[k] = f / expect - 1.0;
    sc_sim_destroy(s);
    sc_model_free(m);
  }
  tune_measured = true;
}

// The pendulum's relative frequency error at crank rate W: test 1's,
// linear between its speeds and beyond them.
static double tune_error(double W) {
  double rpm = W * 30.0 / M_PI;
  int k = rpm < kTuneRpm[1] ? 0 : rpm < kTuneRpm[2] ? 1 : 2;
  double u = (rpm - kTuneRpm[k]) / (kTuneRpm[k + 1] - kTuneRpm[k]);
  return tune_err[k] + u * (tune_err[k + 1] - tune_err[k]);
}

// ---------------------------------------------------------------------------
// 2. The 2nd order at the gearbox input (the clutch damper's torque), speed
// by speed, with the absorber and with the pendulums locked, against the
// model's harmonic response.
//
// The run: each speed held. The mean torque is on from the start, and the
// vehicle flywheels carry the reaction T_m / (2 rr) each, so the settle
// finds the loaded driveline at rest and the SID elements start at their
// preloaded deflections: their strain integrals carry no preload (in the
// run-up the preload puts Delta x / omega_2 into y, 10^2 to 10^3 times the
// vibration's own part, and makes the clutch damper a square-root damper
// of its vibration: docs/driveline.md). What y keeps, the integral of the
// start of the vibration, is measured and goes into the estimate (below).
// The speed is then steady (no sweep), and the window (8 revolutions,
// Hann, after kSettle s) holds 16 whole cycles of order 2.

// [s]: the slowest transient, the pendulums' own swing, decays at
// c / (2 a) = 2 1/s: to e^-8 = 3.4e-4 of its start.
static const double kSettle = 4.0;

// SID's damping term k tg sign(v) sqrt(|y v|) for x = X sin(p), v = w X
// cos(p) and y = y_m - (X / w) cos(p) (a mean part y_m and the vibration's
// integral): its fundamental is k tg X g(u) in phase with v, u = y_m w / X
// (g(0) = 1: the loss factor; g ~ 1.113 sqrt(u) for large u, the square-
// root damper). g is even in u; tabulated in s = u / (1 + u).
enum { kGTable = 2001 };
static double g_table[kGTable];

static double sid_g_exact(double u) {
  const int np = 4000;
  double sum = 0.0;
  for (int i = 0; i < np; ++i) {
    double p = 2.0 * M_PI * (i + 0.5) / np, c = cos(p);
    sum += (c < 0 ? -1.0 : 1.0) * sqrt(fabs(u - c) * fabs(c)) * c;
  }
  return sum * 2.0 / np; // (1 / pi) int ... dp
}

static double sid_g(double u) {
  if (g_table[0] == 0.0)
    for (int i = 0; i < kGTable; ++i) {
      double sv = (double)i / (kGTable - 1) * 0.9999;
      g_table[i] = sid_g_exact(sv / (1.0 - sv)) / sqrt(1.0 + sv / (1.0 - sv));
    }
  u = fabs(u);
  double sv = fmin(u / (1.0 + u), 0.9999) / 0.9999 * (kGTable - 1);
  int i = (int)sv;
  if (i >= kGTable - 1) return g_table[kGTable - 1] * sqrt(1.0 + u);
  return (g_table[i] + (sv - i) * (g_table[i + 1] - g_table[i])) * sqrt(1.0 + u);
}

typedef struct Response {
  double clutch;  // the clutch damper's order-2 torque amplitude [N m]
  double phi;     // one pendulum's swing [rad] (absorber)
  double g[3];    // SID's describing factor: clutch, half-shafts, tires
} Response;

// The chain's steady response at frequency w = 2 W to T2 sin(2 theta):
// engine side (rotor and pendulums: locked, their inertia J_0; free, the
// dynamic inertia J_0 + b^2 w^2 / (m R L W^2 (1 + e)^2 (1 - Phi^2 / 8) -
// a w^2 + j c w) with the step's tuning error e and the circular path's
// detuning at the swing Phi) | clutch damper | gearbox | half-shafts |
// wheels | tires (+ their viscous slip damping) | vehicle, reflected to the
// crank; every SID element as k (1 + j loss g(u)) with its measured mean
// strain integral y_m (ym: clutch, half-shaft, tire). Phi and the g's are
// found by fixed-point iteration.
static Response chain_response(const Numbers *n, double W, double T2,
                               bool locked, const double ym[3], double e) {
  double w = 2.0 * W, w2 = w * w, r2 = n->rr * n->rr;
  double a = pend_a(n), mrl = n->mp * n->R * n->L, b = a + mrl;
  Response out = {0.0, 0.0, {1.0, 1.0, 1.0}};
  double M[4] = {0.0, n->j_g, 2.0 * n->jw * r2, 2.0 * n->jv * r2};
  double kk[3] = {n->kc, 2.0 * r2 * n->kh, 2.0 * r2 * n->kt};
  double loss[3] = {n->lc, n->lh, n->lt}, own[3] = {1.0, n->rr, n->rr};
  double complex q[4] = {0};
  for (int it = 0; it < 200; ++it) {
    double complex pend = mrl * W * W * (1.0 + e) * (1.0 + e) *
                              (1.0 - out.phi * out.phi / 8.0) -
                          a * w2 + I * n->cp * w;
    double complex je = n->j_rotor + n->npend * pend_j0(n);
    if (!locked) je += n->npend * b * b * w2 / pend;
    double complex K[3];
    for (int i = 0; i < 3; ++i) K[i] = kk[i] * (1.0 + I * loss[i] * out.g[i]);
    K[2] += I * w * 2.0 * r2 * n->ct;
    // (K - w^2 M) q = (T2, 0, 0, 0), tridiagonal (Thomas).
    double complex d[4], up[3], rhs[4] = {T2, 0, 0, 0};
    for (int i = 0; i < 4; ++i)
      d[i] = (i > 0 ? K[i - 1] : 0.0) + (i < 3 ? K[i] : 0.0) -
             w2 * (i == 0 ? je : M[i]);
    for (int i = 0; i < 3; ++i) up[i] = -K[i];
    for (int i = 1; i < 4; ++i) {
      double complex f = up[i - 1] / d[i - 1];
      d[i] -= f * up[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    q[3] = rhs[3] / d[3];
    for (int i = 2; i >= 0; --i) q[i] = (rhs[i] - up[i] * q[i + 1]) / d[i];
    double change = 0.0;
    for (int i = 0; i < 3; ++i) {
      double x = fabs(own[i]) * cabs(q[i] - q[i + 1]);
      double g = x > 0.0 ? sid_g(ym[i] * w / x) : 1.0;
      change = fmax(change, fabs(g / out.g[i] - 1.0));
      out.g[i] = sqrt(out.g[i] * g); // relaxed: g falls as X grows
    }
    double phi = locked ? 0.0 : cabs(b * w2 * q[0] / pend);
    change = fmax(change, fabs(phi - out.phi));
    out.phi = 0.5 * (out.phi + phi);
    out.clutch = cabs(K[0] * (q[0] - q[1]));
    if (change < 1e-9) break;
  }
  return out;
}

typedef struct Held {
  double rpm, amp, ym[3], drift; // drift: speed change over the window [-]
} Held;

// One speed held: the order-2 amplitude of the clutch damper's torque
// over 8 revolutions after kSettle, and the mean strain integrals there.
static bool held_speed(int variant, double rpm, double tm, double tv,
                       Held *h) {
  char yaml[512];
  double W = rpm * M_PI / 30.0, window = 8 * 60.0 / rpm;
  snprintf(yaml, sizeof yaml,
           "duration: %.4f\ndt: 1.0e-4\nerp: %.9g\ninputs:\n"
           "  spin.crank_bearing: [[0, %.9g]]\n"
           "  crank_torque.engine: [[0, %.9g]]\n"
           "  torque.vehicle_l.z: [[0, %.9g]]\n"
           "  torque.vehicle_r.z: [[0, %.9g]]\n",
           kSettle + 1.1 * window, scenario_erp(), W, tm, tv, tv);
  Run r;
  memset(&r, 0, sizeof r);
  scError err = {{0}};
  r.m = load_variant(variant);
  r.sc = sc_scenario_load_string(yaml, strlen(yaml), "held.yaml", &err);
  if (!r.m || !r.sc) return false;
  scSimOptions o = sc_sim_default_options();
  o.dt = r.sc->dt;
  // Under the preload the settle ends in a chatter of the light gearbox
  // input (0.006 kg m^2) on the clutch damper's sqrt(|y v|), at about
  // 2e-3 rad/s: 2e-7 rad a step, 1e-5 of the preload's 0.035 rad.
  o.settle_speed = 1e-2;
  o.erp = r.sc->erp;
  r.s = sc_sim_create(r.m, &o, &err);
  r.in = r.s ? sc_sim_inputs_create(r.s, r.sc, &err) : NULL;
  if (r.in) sc_sim_inputs_apply(r.in, r.s, 0.0);
  bool ok = r.in && sc_sim_settle(r.s, &err);
  // The settle under the preload winds the crank up by about 1 rad while
  // the pendulums, free on their pivots with no centrifugal field at rest,
  // stay behind: they are turned back to their centrifugal equilibrium.
  if (ok) set_pendulums(r.s, 0.0);
  ok = ok && sc_sim_inputs_spin(r.in, r.s, &err);
  r.angle = probe(r.s, "engine.angle[rad]");
  r.rpm = probe(r.s, "engine.speed[rpm]");
  const scChannel *clutch = sid_channel(r.s, "clutch_damper");
  int sid[3] = {sid_index(r.m, "clutch_damper"), sid_index(r.m, "halfshaft_l"),
                sid_index(r.m, "tire_l")};
  ok = ok && r.angle && r.rpm && clutch && sid[0] >= 0 && sid[1] >= 0 &&
       sid[2] >= 0;
  if (!ok) fprintf(stderr, "%s\n", err.message);
  Series x = {0};
  double ysum[3] = {0}, a0 = 0.0, rpm0 = 0.0;
  long ny = 0, steps = (long)llround(r.sc->duration / o.dt);
  for (long i = 0; ok && i < steps; ++i) {
    ok = run_step(&r);
    if (sc_sim_time(r.s) < kSettle) continue;
    if (x.n == 0) a0 = *r.angle, rpm0 = *r.rpm;
    if (*r.angle > a0 + 8.1 * 2.0 * M_PI) break;
    series_push(&x, *r.angle, clutch->total, *r.rpm);
    for (int k = 0; k < 3; ++k) ysum[k] += sc_sim_axis_sid(r.s, sid[k])->state.y;
    ++ny;
  }
  double rr[1], amp[1];
  ok = ok && x.n > 100 && order_track(&x, 2.0, rr, amp, 1) == 1;
  if (ok) {
    h->rpm = rr[0];
    h->amp = amp[0];
    h->drift = x.rpm[x.n - 1] / rpm0 - 1.0;
    for (int k = 0; k < 3; ++k) h->ym[k] = ysum[k] / (double)ny;
  }
  series_free(&x);
  run_free(&r);
  return ok;
}

static void test_absorber_order2_speed_by_speed(void) {
  if (!tune_measured) test_absorber_follows_the_order();
  scModel *m = load_variant(kAbsorber);
  scScenario *sc = sc_scenario_load(kRunup, NULL);
  ENSURE(m && sc);
  Numbers n = numbers(m);
  // The run-up's mean torque; its reaction on the two vehicle flywheels.
  double tm = sc_scenario_value(sc_scenario_find(sc, "crank_torque.engine"),
                                1e9, NULL);
  double tv = -tm / (2.0 * n.rr);
  const char *dir = getenv("SIDCAR_DRIVELINE_DATA");
  FILE *dat = NULL;
  if (dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/driveline_order2.dat", dir);
    dat = fopen(path, "w");
    if (dat) fprintf(dat, "# rpm, clutch-damper order-2 torque [N m]: locked "
                          "measured, estimate; absorber measured, estimate, "
                          "tolerance\n");
  }
  double worst = 0.0, red_lo = 1e300;
  for (double rpm = 1200; rpm <= 4000; rpm += 400) {
    Held lk, ab;
    ENSURE(held_speed(kLocked, rpm, tm, tv, &lk));
    ENSURE(held_speed(kAbsorber, rpm, tm, tv, &ab));
    double Wl = lk.rpm * M_PI / 30.0, Wa = ab.rpm * M_PI / 30.0;
    double t2l = order2_torque(&n, tm, Wl), t2a = order2_torque(&n, tm, Wa);
    Response pl = chain_response(&n, Wl, t2l, true, lk.ym, 0.0);
    Response pa = chain_response(&n, Wa, t2a, false, ab.ym, tune_error(Wa));
    Response p0 = chain_response(&n, Wa, t2a, false, ab.ym, 0.0);
    Response pal = chain_response(&n, Wa, t2a, true, ab.ym, 0.0);
    const double no_y[3] = {0.0, 0.0, 0.0};
    Response py = chain_response(&n, Wa, t2a, false, no_y, tune_error(Wa));
    // The tolerance, twice the sum of what the estimate leaves out (each
    // an estimate of its order):
    // - the step's detuning of the pendulum in forced motion, known from
    //   test 1's free swing to its own size: the whole change it makes;
    // - the pendulum's nonlinearity beyond the circular path's Phi^2 / 8:
    //   the coupling a + m R L cos(phi) falls by about Phi^2 / 4 over the
    //   swing, the dynamic inertia (its square) by Phi^2 / 2;
    // - what is left of the start: the flywheel starts as if locked, and
    //   the pendulums' swing decays at c / (2 a): (locked / absorber)
    //   e^(-c / (2 a) kSettle);
    // - the harmonics of SID's damping force (the describing function
    //   keeps its fundamental): a square-root damper's 3rd is 1/7 of it;
    //   it comes back into the fundamental through the same nonlinearity,
    //   (1/7)^2 of the part of the estimate the strain integrals' mean
    //   makes.
    double e_step = fabs(pa.clutch - p0.clutch) / pa.clutch;
    double e_sid = fabs(pa.clutch - py.clutch) / pa.clutch / 49.0;
    double e_nl = pa.phi * pa.phi / 2.0;
    double e_tr = pal.clutch / pa.clutch *
                  exp(-n.cp / (2.0 * pend_a(&n)) * kSettle);
    double tol = 2.0 * (e_step + e_nl + e_tr + e_sid);
    double err = ab.amp / pa.clutch - 1.0;
    printf("  %4.0f rpm: absorber %.5f N m, estimate %.5f N m (%+.1f%%, "
           "tolerance %.1f%%: step %.1f%%, swing %.3f rad %.1f%%, start "
           "%.1f%%, SID %.1f%%); locked %.4f N m, estimate %.4f (%+.1f%%); reduction "
           "%.1fx; g %.1f %.1f / %.1f %.1f\n", rpm, ab.amp, pa.clutch,
           100.0 * err, 100.0 * tol, 100.0 * e_step, pa.phi, 100.0 * e_nl,
           100.0 * e_tr, 100.0 * e_sid, lk.amp, pl.clutch, 100.0 * (lk.amp / pl.clutch - 1.0),
           lk.amp / ab.amp, pl.g[0], pl.g[1], pa.g[0], pa.g[1]);
    ENSURE(fabs(err) <= tol);
    ENSURE(fabs(ab.drift) < 1e-3); // the speed held (the estimate's W)
    worst = fmax(worst, fabs(err) / tol);
    red_lo = fmin(red_lo, lk.amp / ab.amp);
    if (dat) fprintf(dat, "%.1f %.6g %.6g %.6g %.6g %.6g\n", rpm, lk.amp,
                     pl.clutch, ab.amp, pa.clutch, tol);
  }
  printf("  worst |error| / tolerance %.2f; smallest reduction %.1fx\n",
         worst, red_lo);
  if (dat) fclose(dat);
  sc_scenario_free(sc);
  sc_model_free(m);
}

// ---------------------------------------------------------------------------
// 3. Shuffle (SHR): the tip-in of the startup rings the mode in which the
// engine side swings against the vehicle on the half-shafts and tires.
// Estimate: the undamped chain reflected to the crank, engine side (crank,
// flywheel, pendulums as locked: the mode is far below their resonance) |
// clutch damper | gearbox and differential | 2 half-shafts | 2 wheels |
// 2 tires | 2 vehicle flywheels; its lowest non-zero eigenfrequency.

// det(K(w) - w^2 M) of the chain, K with k (1 + j loss) for the SID
// elements and j w c for the tires' viscous slip damping.
static double complex chain_det(const Numbers *n, double complex w) {
  double r2 = n->rr * n->rr;
  double J[4] = {n->j_rotor + n->npend * pend_j0(n), n->j_g, 2.0 * n->jw * r2,
                 2.0 * n->jv * r2};
  double complex k[3] = {n->kc * (1.0 + I * n->lc),
                         2.0 * n->kh * r2 * (1.0 + I * n->lh),
                         2.0 * r2 * (n->kt * (1.0 + I * n->lt) + I * w * n->ct)};
  double complex f0 = 1.0, f1 = k[0] - w * w * J[0];
  for (int i = 1; i < 4; ++i) {
    double complex d = (i < 3 ? k[i] : 0.0) + k[i - 1] - w * w * J[i];
    double complex f2 = d * f1 - k[i - 1] * k[i - 1] * f0;
    f0 = f1;
    f1 = f2;
  }
  return f1;
}

// The shuffle's damped frequency [Hz]: Newton on the complex root near the
// undamped one (found on the real axis with no loss, no damping).
static double shuffle_estimate(const Numbers *n, double *undamped) {
  Numbers u = *n;
  u.lc = u.lh = u.lt = u.ct = 0.0;
  double w0 = NAN, prev = creal(chain_det(&u, 2.0 * M_PI * 0.2));
  for (double f = 0.2; f < 50.0 && isnan(w0); f += 0.01) {
    double d = creal(chain_det(&u, 2.0 * M_PI * (f + 0.01)));
    if ((prev < 0) != (d < 0)) w0 = 2.0 * M_PI * (f + 0.005);
    prev = d;
  }
  double complex w = w0;
  for (int it = 0; it < 60; ++it) { // undamped root, then damped
    const Numbers *q = it < 30 ? &u : n;
    double h = 1e-6 * cabs(w);
    double complex d = (chain_det(q, w + h) - chain_det(q, w - h)) / (2.0 * h);
    w -= chain_det(q, w) / d;
    if (it == 29) *undamped = creal(w) / (2.0 * M_PI);
  }
  return creal(w) / (2.0 * M_PI);
}

static void test_shuffle_frequency(void) {
  Run r;
  ENSURE(run_start(&r, kAbsorber, kStartup));
  Numbers n = numbers(r.m);
  double f_undamped = 0.0, f_est = shuffle_estimate(&n, &f_undamped);
  const scChannel *hs = sid_channel(r.s, "halfshaft_l");
  ENSURE(hs);
  Series sr = {0};
  long steps = run_steps(&r);
  double dt = sc_sim_default_options().dt;
  for (long i = 0; i < steps; ++i) {
    ENSURE(run_step(&r));
    series_push(&sr, *r.angle, hs->total, 0.0);
  }
  // Smooth over one crank revolution (removes the engine orders without
  // moving the shuffle's extrema), then take its extrema after the tip-in.
  double *sm = calloc((size_t)sr.n, sizeof *sm), *pre = calloc((size_t)sr.n + 1, sizeof *pre);
  for (long i = 0; i < sr.n; ++i) pre[i + 1] = pre[i] + sr.x[i];
  long lo = 0, hi = 0;
  for (long i = 0; i < sr.n; ++i) {
    while (sr.a[lo] < sr.a[i] - M_PI) ++lo;
    while (hi < sr.n - 1 && sr.a[hi + 1] <= sr.a[i] + M_PI) ++hi;
    sm[i] = (pre[hi + 1] - pre[lo]) / (double)(hi + 1 - lo);
  }
  double tx[8];
  int nx = 0;
  const long w = (long)(0.08 / dt);
  for (long i = (long)(0.12 / dt); i < sr.n - w && nx < 8; ++i) {
    bool mx = true, mn = true;
    for (long j = i - w; j <= i + w && (mx || mn); ++j) {
      if (sm[j] > sm[i]) mx = false;
      if (sm[j] < sm[i]) mn = false;
    }
    if (mx || mn) {
      tx[nx++] = (i + 1) * dt;
      i += w;
    }
  }
  free(sm);
  free(pre);
  series_free(&sr);
  run_free(&r);
  ENSURE(nx >= 5);
  double period = 0.5 * ((tx[2] - tx[0]) + (tx[3] - tx[1]));
  printf("  half-shaft torque extrema at %.3f %.3f %.3f %.3f %.3f s: shuffle "
         "%.3f Hz; estimate from the model %.3f Hz (%+.1f%%; undamped "
         "%.3f Hz)\n", tx[0], tx[1], tx[2], tx[3], tx[4], 1.0 / period, f_est,
         100.0 * (1.0 / period / f_est - 1.0), f_undamped);
  ENSURE_REL(1.0 / period, f_est, 0.05);
}

// ---------------------------------------------------------------------------
// 4. The startup with omega_2 = 8 and with the moving average off: with it,
// y = int (x - zbar) dt, and zbar follows x at omega_2, so y gathers at
// most the change of the deflection over omega_2 (the bound tested, with a
// factor 2 for the oscillation on top); without it y = int x dt grows with
// the preload for 1 / omega_1 = 100 s.

static void startup_y(int variant, double *ymax, double *ymid, double *yend,
                      double *dxmax, bool *ok) {
  Run r;
  *ok = run_start(&r, variant, kStartup);
  if (!*ok) return;
  int ns = r.m->nsid;
  double x0[16];
  for (int i = 0; i < ns && i < 16; ++i) {
    x0[i] = sc_sim_axis_sid(r.s, i)->channel.x;
    ymax[i] = ymid[i] = yend[i] = dxmax[i] = 0.0;
  }
  long steps = run_steps(&r);
  for (long k = 0; k < steps && *ok; ++k) {
    *ok = run_step(&r);
    for (int i = 0; i < ns && i < 16; ++i) {
      const scOdeAxisSid *e = sc_sim_axis_sid(r.s, i);
      ymax[i] = fmax(ymax[i], fabs(e->state.y));
      dxmax[i] = fmax(dxmax[i], fabs(e->channel.x - x0[i]));
      if (k == steps / 2) ymid[i] = fabs(e->state.y);
      yend[i] = fabs(e->state.y);
    }
  }
  run_free(&r);
}

static void test_moving_average_keeps_y_bounded(void) {
  scModel *m = load_variant(kAbsorber);
  ENSURE(m);
  int ns = m->nsid;
  ENSURE(ns <= 16);
  double ym8[16], yh8[16], ye8[16], dx8[16], ym0[16], yh0[16], ye0[16], dx0[16];
  bool ok8, ok0;
  scScenario *sc = sc_scenario_load(kStartup, NULL);
  ENSURE(sc);
  double duration = sc->duration;
  sc_scenario_free(sc);
  startup_y(kAbsorber, ym8, yh8, ye8, dx8, &ok8);
  startup_y(kNoMovingAverage, ym0, yh0, ye0, dx0, &ok0);
  ENSURE(ok8 && ok0);
  for (int i = 0; i < ns; ++i) {
    double w2 = m->sid[i].params.omega2, bound = 2.0 * dx8[i] / w2;
    printf("  %-14s omega_2 = %g: max |y| %.3g rad s (bound 2 max|dx| / "
           "omega_2 = %.3g); omega_2 = 0: |y| %.3g at 1.25 s, %.3g at 2.5 s\n",
           m->sid[i].name, w2, ym8[i], bound, yh0[i], ye0[i]);
    ENSURE(ym8[i] <= bound);
    // Without it y = int x dt: at least x_mean T / 2 for a preload that
    // builds up during the run, against the bound 2 x_max / omega_2 with
    // x_max <= 2 x_mean (the tip-in's overshoot): omega_2 T / 8 times it.
    ENSURE(ye0[i] > w2 * duration / 8.0 * bound);
    ENSURE(ye0[i] > 1.5 * yh0[i]); // and still growing with the preload
  }
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_absorber_follows_the_order, filter);
  RUN_TEST(test_absorber_order2_speed_by_speed, filter);
  RUN_TEST(test_shuffle_frequency, filter);
  RUN_TEST(test_moving_average_keeps_y_bounded, filter);
  TEST_MAIN_END();
}
