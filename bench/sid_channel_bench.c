// Benchmark: nanoseconds per SID channel update (sc_sid_step) for three
// backbones, against a viscous spring-damper f = k x + c v run through the
// same loop (same channel arrays, same input history, same call through a
// function pointer, same stores). Ratios are the figure of merit; the
// absolute ns depend on the machine.
//
// Usage: sid_channel_bench [steps [repeats]]
//   steps   time steps per measurement (each updates every channel once)
//   repeats measurements per case; the minimum is reported
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sidcar/curve.h"
#include "sidcar/error.h"
#include "sidcar/sid.h"

enum {
  kChannels = 64,        // SID channels updated per time step
  kHistory = 1024,       // samples of the precomputed input period
  kHistoryMask = kHistory - 1,
  kTablePoints = 20,     // points of the tabulated backbone
  kDefaultSteps = 80000, // ~3 s in all on a 2-core machine
  kDefaultRepeats = 7,
};

static const double kDt = 1e-3;        // step [s]
static const double kK = 2.0e4;        // linear stiffness [N/m]
static const double kC = 1.5e3;        // viscous damping of the baseline [N s/m]
static const double kLoss = 0.25;      // tg(phi)
static const double kOmega = 6.0;      // omega_1 = omega_2 [1/s]
static const double kStopGap = 0.03;   // compression stop gap [m]
static const double kStopCoef = 2.0e6; // stop coefficient [N/m^2]
static const double kTableHalf = 0.06; // table spans [-0.06, 0.06] m
static const double kAmplitude = 0.0605; // sweep: whole table, into the stop

// Same signature as sc_sid_step, so both go through the same indirect call.
typedef scSidForce (*scStepFn)(const scSidParams *, scSidState *, double,
                               double, double);

// The baseline: a viscous spring-damper, k in curve.k, c in fixed_ks. It
// touches the state like the SID step does (element time) so that the
// memory traffic per channel is the same shape.
static scSidForce viscous_step(const scSidParams *p, scSidState *s, double x,
                               double v, double dt) {
  s->t += dt;
  scSidForce out;
  out.spring = p->curve.k * x;
  out.damping = p->fixed_ks * v;
  out.total = out.spring + out.damping;
  return out;
}

static volatile double g_sink; // every force ends up here

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

// Input: one period of a displacement history shared by all channels, each
// channel at its own phase; x and v are precomputed so that generating them
// is not timed. Two harmonics so that the sweep is not a pure sine; it
// covers the whole table, a little of its extrapolation, and the stop.
typedef struct Input {
  double x[kHistory];
  double v[kHistory];
  unsigned offset[kChannels];
} Input;

static void make_input(Input *in) {
  const double w = 2.0 * M_PI / (kHistory * kDt); // one period per history
  for (unsigned i = 0; i < kHistory; ++i) {
    double t = i * kDt;
    // peaks at exactly +-kAmplitude (at a quarter period), flat-topped
    in->x[i] = kAmplitude * (0.85 * sin(w * t) - 0.15 * sin(3.0 * w * t));
    in->v[i] = kAmplitude * w * (0.85 * cos(w * t) - 0.45 * cos(3.0 * w * t));
  }
  for (unsigned c = 0; c < kChannels; ++c)
    in->offset[c] = (c * 37u) & kHistoryMask; // spread, not in lock-step
}

// The timed loop: every step updates every channel once, the force is
// stored per channel and summed into the sink after the step.
static double run_called(scStepFn step, const scSidParams *params,
                         scSidState *states, double *forces, const Input *in,
                         long steps) {
  double sum = 0.0;
  double t0 = now_ns();
  for (long s = 0; s < steps; ++s) {
    unsigned base = (unsigned)s & kHistoryMask;
    for (unsigned c = 0; c < kChannels; ++c) {
      unsigned j = (base + in->offset[c]) & kHistoryMask;
      scSidForce f = step(&params[c], &states[c], in->x[j], in->v[j], kDt);
      forces[c] = f.total;
    }
    for (unsigned c = 0; c < kChannels; ++c) sum += forces[c];
  }
  double t1 = now_ns();
  g_sink += sum;
  return t1 - t0;
}

// The same loop with the viscous law written inline (no call): the floor
// of the loop itself, for reference only.
static double run_inline(const scSidParams *params, scSidState *states,
                         double *forces, const Input *in, long steps) {
  double sum = 0.0;
  double t0 = now_ns();
  for (long s = 0; s < steps; ++s) {
    unsigned base = (unsigned)s & kHistoryMask;
    for (unsigned c = 0; c < kChannels; ++c) {
      unsigned j = (base + in->offset[c]) & kHistoryMask;
      states[c].t += kDt;
      forces[c] = params[c].curve.k * in->x[j] + params[c].fixed_ks * in->v[j];
    }
    for (unsigned c = 0; c < kChannels; ++c) sum += forces[c];
  }
  double t1 = now_ns();
  g_sink += sum;
  return t1 - t0;
}

typedef enum CaseKind { CASE_INLINE, CASE_CALLED } CaseKind;

typedef struct Case {
  const char *name;
  const char *scheme;
  CaseKind kind;
  scStepFn step;
  scSidParams params[kChannels];
  double best_ns; // minimum over the repeats, per update
} Case;

static void fill_params(Case *cs, const scCurve *curve, double damping,
                        scSidScheme scheme, scSidStiffness stiffness) {
  for (unsigned c = 0; c < kChannels; ++c) {
    scSidParams p = sc_sid_default(kK, kLoss, kOmega);
    p.curve = *curve; // table arrays shared, owned by the caller's curve
    if (p.curve.kind == SC_CURVE_LINEAR) p.curve.k = kK * (1.0 + 0.002 * c);
    p.fixed_ks = damping;
    p.scheme = scheme;
    p.stiffness = stiffness;
    cs->params[c] = p;
  }
}

static void check_params(const Case *cs) {
  scError err;
  for (unsigned c = 0; c < kChannels; ++c) {
    if (cs->step != sc_sid_step) break;
    if (!sc_sid_validate(&cs->params[c], &err)) {
      fprintf(stderr, "sid_channel_bench: case %s: %s\n", cs->name,
              err.message);
      exit(1);
    }
  }
}

// One measurement: fresh states (not timed), one untimed warm-up step so
// that the coefficient cache is filled, then `steps` timed steps.
static double measure(Case *cs, const Input *in, long steps) {
  scSidState states[kChannels];
  double forces[kChannels];
  for (unsigned c = 0; c < kChannels; ++c) states[c] = sc_sid_state_zero();
  memset(forces, 0, sizeof forces);
  // Read through a volatile so the compiler cannot specialise the loop for
  // one step function (and inline the baseline): both pay the same call.
  scStepFn volatile pick = cs->step;
  double ns;
  if (cs->kind == CASE_INLINE) {
    ns = run_inline(cs->params, states, forces, in, steps);
  } else {
    run_called(pick, cs->params, states, forces, in, 1);
    ns = run_called(pick, cs->params, states, forces, in, steps);
  }
  for (unsigned c = 0; c < kChannels; ++c) {
    if (!isfinite(forces[c])) {
      fprintf(stderr, "sid_channel_bench: case %s: non-finite force\n",
              cs->name);
      exit(1);
    }
  }
  return ns / ((double)steps * kChannels);
}

static long parse_count(const char *arg, const char *what) {
  char *end = NULL;
  errno = 0;
  long n = strtol(arg, &end, 10);
  if (errno != 0 || end == arg || *end != '\0' || n < 1) {
    fprintf(stderr,
            "sid_channel_bench: %s must be a positive integer (got '%s')\n"
            "usage: sid_channel_bench [steps [repeats]]\n",
            what, arg);
    exit(2);
  }
  return n;
}

int main(int argc, char **argv) {
  long steps = kDefaultSteps;
  long repeats = kDefaultRepeats;
  if (argc > 3) {
    fprintf(stderr, "usage: sid_channel_bench [steps [repeats]]\n");
    return 2;
  }
  if (argc > 1) steps = parse_count(argv[1], "steps");
  if (argc > 2) repeats = parse_count(argv[2], "repeats");

  static Input in;
  make_input(&in);

  scCurve linear = sc_curve_linear(kK);
  scCurve stop = sc_curve_linear(kK);
  stop.compression.enabled = true;
  stop.compression.gap = kStopGap;
  stop.compression.coef = kStopCoef;
  stop.compression.exponent = 2.0;

  // The table samples the linear + stop backbone (so the two compare).
  double tx[kTablePoints], tf[kTablePoints];
  for (unsigned i = 0; i < kTablePoints; ++i) {
    tx[i] = -kTableHalf + 2.0 * kTableHalf * i / (kTablePoints - 1);
    tf[i] = sc_curve_force(&stop, tx[i]);
  }
  scCurve table;
  scError err;
  if (!sc_curve_table(&table, tx, tf, kTablePoints, &err)) {
    fprintf(stderr, "sid_channel_bench: %s\n", err.message);
    return 1;
  }

  static Case cases[] = {
      {.name = "viscous k x + c v (inline)", .scheme = "-",
       .kind = CASE_INLINE},
      {.name = "viscous k x + c v (called)", .scheme = "-",
       .kind = CASE_CALLED, .step = viscous_step},
      {.name = "SID linear", .scheme = "exact", .kind = CASE_CALLED,
       .step = sc_sid_step},
      {.name = "SID linear", .scheme = "paper", .kind = CASE_CALLED,
       .step = sc_sid_step},
      {.name = "SID linear + stop (p=2)", .scheme = "exact",
       .kind = CASE_CALLED, .step = sc_sid_step},
      {.name = "SID table 20 pts", .scheme = "exact", .kind = CASE_CALLED,
       .step = sc_sid_step},
      {.name = "SID table 20 pts, tangent ks", .scheme = "exact",
       .kind = CASE_CALLED, .step = sc_sid_step},
      {.name = "SID linear", .scheme = "reversal", .kind = CASE_CALLED,
       .step = sc_sid_step},
      {.name = "Prony ladder, 4 states", .scheme = "ladder",
       .kind = CASE_CALLED, .step = sc_sid_step},
      {.name = "Prony ladder, 8 states", .scheme = "ladder",
       .kind = CASE_CALLED, .step = sc_sid_step},
      {.name = "SID linear", .scheme = "tracking", .kind = CASE_CALLED,
       .step = sc_sid_step},
  };
  enum { kCases = sizeof cases / sizeof cases[0], kBaseline = 1 };
  fill_params(&cases[0], &linear, kC, SC_SID_EXACT, SC_SID_SECANT);
  fill_params(&cases[1], &linear, kC, SC_SID_EXACT, SC_SID_SECANT);
  fill_params(&cases[2], &linear, 0.0, SC_SID_EXACT, SC_SID_SECANT);
  fill_params(&cases[3], &linear, 0.0, SC_SID_PAPER, SC_SID_SECANT);
  fill_params(&cases[4], &stop, 0.0, SC_SID_EXACT, SC_SID_SECANT);
  fill_params(&cases[5], &table, 0.0, SC_SID_EXACT, SC_SID_SECANT);
  fill_params(&cases[6], &table, 0.0, SC_SID_EXACT, SC_SID_TANGENT);
  fill_params(&cases[7], &linear, 0.0, SC_SID_REVERSAL, SC_SID_SECANT);
  fill_params(&cases[8], &linear, 0.0, SC_SID_LADDER, SC_SID_SECANT);
  fill_params(&cases[9], &linear, 0.0, SC_SID_LADDER, SC_SID_SECANT);
  fill_params(&cases[10], &linear, 0.0, SC_SID_TRACKING, SC_SID_SECANT);
  // The ladders' band: omega_1 .. 1000 omega_1 (three decades).
  for (unsigned c = 0; c < kChannels; ++c) {
    cases[8].params[c].omega2 = cases[9].params[c].omega2 = 1e3 * kOmega;
    cases[8].params[c].states = 4;
    cases[9].params[c].states = 8;
  }

  for (unsigned k = 0; k < kCases; ++k) {
    check_params(&cases[k]);
    cases[k].best_ns = INFINITY;
  }

  // Round-robin over the cases so that slow drifts of the machine (other
  // load, frequency) hit every case alike; keep the minimum of each.
  double t_start = now_ns();
  for (long r = 0; r < repeats; ++r) {
    for (unsigned k = 0; k < kCases; ++k) {
      double ns = measure(&cases[k], &in, steps);
      if (ns < cases[k].best_ns) cases[k].best_ns = ns;
    }
  }
  double total_s = (now_ns() - t_start) * 1e-9;

  printf("sid_channel_bench: %d channels x %ld steps, best of %ld, "
         "dt = %g s, %.2f s in all\n",
         kChannels, steps, repeats, kDt, total_s);
  unsigned in_stop = 0, outside_table = 0;
  for (unsigned i = 0; i < kHistory; ++i) {
    in_stop += in.x[i] > kStopGap;
    outside_table += fabs(in.x[i]) > kTableHalf;
  }
  printf("x sweeps +-%g m: %.0f%% of updates in the stop (gap %g m), "
         "%.0f%% beyond the table (+-%g m)\n",
         kAmplitude, 100.0 * in_stop / kHistory, kStopGap,
         100.0 * outside_table / kHistory, kTableHalf);
  printf("ratio = ns / ns of \"%s\"; paper = ns / ns of SID linear exact "
         "(the paper's law)\n\n", cases[kBaseline].name);
  printf("%-30s %-8s %10s %8s %8s\n", "case", "scheme", "ns/update", "ratio",
         "paper");
  double base = cases[kBaseline].best_ns, paper = cases[2].best_ns;
  for (unsigned k = 0; k < kCases; ++k) {
    printf("%-30s %-8s %10.2f %8.2f %8.2f\n", cases[k].name, cases[k].scheme,
           cases[k].best_ns, cases[k].best_ns / base,
           cases[k].best_ns / paper);
  }

  sc_curve_release(&table);
  return 0;
}
