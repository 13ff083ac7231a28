// The simulation: builds the ODE world from a model (the structure, then
// every kind of the table in order), steps it, finds the static
// equilibrium, and watches for divergence. It knows no kind's details:
// each kind's hooks (sidcar/sim_kind.h) do their part.
#include "sidcar/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

scSimOptions sc_sim_default_options(void) {
  scSimOptions o;
  memset(&o, 0, sizeof o);
  o.dt = 1e-4;
  o.gravity[2] = -9.81;
  o.quickstep = false;
  o.quickstep_iters = 50;
  o.settle_max_s = 30.0;
  o.settle_speed = 1e-6;
  o.accel_steps = 1;
  o.max_speed = 1e3;
  o.max_rate = 1e5;
  o.ground = false;
  o.slope_rad = 0.0;
  o.contact_mu = 1.0;
  o.contact_k = 1e7;
  o.contact_c = 1e4;
  return o;
}

static void set_step_bounds(scSim *s);

scSim *sc_sim_create(const scModel *m, const scSimOptions *o, scError *err) {
  if (sc_model_blocks_run(m, err)) return NULL;
  if (!(o->dt > 0.0) || !isfinite(o->dt)) {
    sc_error_set(err, "time step must be > 0 (got %g)", o->dt);
    return NULL;
  }
  scSim *s = sc_calloc(1, sizeof *s);
  if (!s) {
    sc_error_set(err, "out of memory");
    return NULL;
  }
  s->model = m;
  s->opt = *o;
  if (s->opt.accel_steps < 1) s->opt.accel_steps = 1;
  dInitODE2(0);
  s->world = dWorldCreate();
  s->joints = dJointGroupCreate(0);
  dWorldSetGravity(s->world, o->gravity[0], o->gravity[1], o->gravity[2]);
  if (o->erp > 0.0) dWorldSetERP(s->world, o->erp);
  if (o->cfm > 0.0) dWorldSetCFM(s->world, o->cfm);
  const scSimKind *const *table;
  int nkind = scs_kind_table(&table);
  s->body = sc_calloc((size_t)m->nbody, sizeof *s->body);
  s->link_in_body = sc_calloc((size_t)m->nlink, sizeof *s->link_in_body);
  s->link_zero = sc_calloc((size_t)m->nlink, sizeof *s->link_zero);
  s->joint_id = sc_calloc((size_t)m->njoint, sizeof *s->joint_id);
  s->com_shift = sc_calloc((size_t)m->nbody, sizeof *s->com_shift);
  s->vel_prev = sc_calloc((size_t)m->nbody * (size_t)s->opt.accel_steps,
                          sizeof *s->vel_prev);
  s->acc = sc_calloc((size_t)m->nbody, sizeof *s->acc);
  s->step_bound = sc_calloc((size_t)m->nbody, sizeof *s->step_bound);
  s->ext_torque = sc_calloc((size_t)m->nbody, sizeof *s->ext_torque);
  s->kind = sc_calloc((size_t)nkind, sizeof *s->kind);
  s->forces = sc_force_registry_create();
  if (!s->body || !s->link_in_body || !s->link_zero || !s->joint_id ||
      !s->com_shift ||
      !s->vel_prev || !s->acc || !s->step_bound || !s->ext_torque ||
      !s->kind || !s->forces) {
    sc_error_set(err, "out of memory");
    sc_sim_destroy(s);
    return NULL;
  }
  sc_model_link_poses_zero(m, s->link_zero);
  if (!scs_build_structure(s, err) || !scs_projection_build(s, err)) {
    sc_sim_destroy(s);
    return NULL;
  }
  for (int k = 0; k < nkind; ++k) {
    KindData *kd = &s->kind[s->nkind++];
    kd->kind = table[k];
    kd->built = true;
    if (!kd->kind->build(s, &kd->data, err)) {
      sc_sim_destroy(s);
      return NULL;
    }
  }
  set_step_bounds(s);
  return s;
}

void sc_sim_destroy(scSim *s) {
  if (!s) return;
  // Kinds in reverse: tire probes sit on bodies and spaces, before the
  // collision kind and the world go.
  for (int k = s->nkind - 1; k >= 0; --k)
    if (s->kind[k].built && s->kind[k].kind->destroy)
      s->kind[k].kind->destroy(s, s->kind[k].data);
  if (s->forces) sc_force_registry_destroy(s->forces);
  if (s->joints) dJointGroupDestroy(s->joints);
  if (s->world) {
    dWorldDestroy(s->world);
    dCloseODE();
  }
  scs_projection_free(s->projection);
  free(s->kind);
  free(s->body);
  free(s->link_in_body);
  free(s->link_zero);
  free(s->joint_id);
  free(s->com_shift);
  free(s->vel_prev);
  free(s->step_bound);
  free(s->acc);
  free(s->ext_torque);
  free(s->input);
  free(s->input_slot);
  free(s->probe);
  free(s);
}

static bool check_state(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int b = 0; b < m->nbody; ++b) {
    if (!s->body[b]) continue;
    const dReal *p = dBodyGetPosition(s->body[b]);
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    const dReal *w = dBodyGetAngularVel(s->body[b]);
    double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    bool finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]) &&
                  isfinite(speed) && isfinite(rate);
    const char *name = m->link[m->body[b].root_link].name;
    if (!finite) {
      sc_error_set(err, "t = %.6g s: body '%s': the state is no longer "
                        "finite (the run diverged)", s->time, name);
      return false;
    }
    if (speed > s->opt.max_speed || rate > s->opt.max_rate) {
      sc_error_set(err, "t = %.6g s: body '%s' runs away (speed %.3g m/s, "
                        "rate %.3g rad/s): the run diverged", s->time, name,
                   speed, rate);
      return false;
    }
  }
  const scForceRegistry *r = s->forces;
  for (int i = 0; i < sc_force_registry_count(r); ++i) {
    for (int c = 0; c < sc_force_registry_channel_count(r, i); ++c) {
      const scChannel *ch = sc_force_registry_channel(r, i, c);
      if (!isfinite(ch->total) || !isfinite(ch->x)) {
        sc_error_set(err, "t = %.6g s: element '%s' channel %s: the force "
                          "is no longer finite (the run diverged)", s->time,
                     sc_force_registry_name(r, i),
                     sc_force_registry_channel_name(r, i, c));
        return false;
      }
    }
  }
  return true;
}

// Wall clock [s] for scSimProfile.
static double prof_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Adds the time since *t0 to *sum and restarts *t0.
static void prof_lap(double *sum, double *t0) {
  double t = prof_now();
  *sum += t - *t0;
  *t0 = t;
}

void sc_sim_set_profile(scSim *s, scSimProfile *p) { s->prof = p; }

void sc_sim_set_settle_monitor(scSim *s, scSettleMonitor fn, void *user) {
  s->settle_monitor = fn;
  s->settle_user = user;
}

void sc_sim_settle_result(const scSim *s, double *settle_s, double *speed) {
  if (settle_s) *settle_s = s->settle_s;
  if (speed) *speed = s->settle_residual;
}

double sc_sim_settle_force_residual(const scSim *s) { return s->settle_force; }

// The mean acceleration over the last n steps of step number `step`: the
// slot of the step n ago is read, then takes this step's velocity.
static void update_accelerations(scSim *s, long step) {
  int n = s->opt.accel_steps;
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b]) continue;
    double v[3];
    scs_body_com(s, b, NULL, v);
    double *old = s->vel_prev[(size_t)b * n + (size_t)(step % n)];
    for (int i = 0; i < 3; ++i) {
      s->acc[b][i] = (v[i] - old[i]) / (n * s->opt.dt);
      old[i] = v[i];
    }
  }
}

// The force element channel with the largest force, non-finite first (for
// the message when a body's force is out of bounds).
static void worst_channel(const scSim *s, char *out, size_t size) {
  const scForceRegistry *r = s->forces;
  double worst = -1.0;
  snprintf(out, size, "no force element");
  for (int i = 0; i < sc_force_registry_count(r); ++i)
    for (int c = 0; c < sc_force_registry_channel_count(r, i); ++c) {
      const scChannel *ch = sc_force_registry_channel(r, i, c);
      double f = isfinite(ch->total) ? fabs(ch->total) : HUGE_VAL;
      if (!(f > worst)) continue;
      worst = f;
      snprintf(out, size, "element '%.100s' channel %.20s (%.3g)",
               sc_force_registry_name(r, i),
               sc_force_registry_channel_name(r, i, c), ch->total);
    }
}

// The force and torque [N, N m] that change body b's speed by the speed
// limit and its rate by the rate limit in one step: |F| dt / m and
// |T| dt / trace(I) (trace(I) bounds the largest principal moment, so a
// torque over it is a certain runaway).
static void body_step_limits(const scSim *s, int b, double *f, double *t) {
  dMass mass;
  dBodyGetMass(s->body[b], &mass);
  *f = s->opt.max_speed * mass.mass / s->opt.dt;
  *t = s->opt.max_rate * (mass.I[0] + mass.I[5] + mass.I[10]) / s->opt.dt;
}

// The bounds check_forces compares with, squared, once: masses and the
// step do not change during a run.
static void set_step_bounds(scSim *s) {
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b]) continue;
    double f, t;
    body_step_limits(s, b, &f, &t);
    s->step_bound[b][0] = f * f;
    s->step_bound[b][1] = t * t;
  }
}

// Before ODE sees the forces: every body's force and torque finite and
// within what one step can take without running away (body_step_limits).
// ODE aborts on the non-finite quaternions such forces make. In the step
// loop: squared norms against bounds computed once.
static bool check_forces(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int b = 0; b < m->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    const dReal *f = dBodyGetForce(s->body[b]);
    const dReal *t = dBodyGetTorque(s->body[b]);
    double f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    double t2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    if (f2 <= s->step_bound[b][0] && t2 <= s->step_bound[b][1]) continue;
    double fl, tl; // NaN or over: the message, with the changes per step
    body_step_limits(s, b, &fl, &tl);
    double fn = sqrt(f2), tn = sqrt(t2);
    double dv = fn / fl * s->opt.max_speed, dw = tn / tl * s->opt.max_rate;
    char who[200];
    worst_channel(s, who, sizeof who);
    sc_error_set(err, "t = %.6g s: body '%s': the force %.3g N and torque "
                      "%.3g N*m on it would change its speed by %.3g m/s "
                      "and its rate by %.3g rad/s in one step (limits %g, "
                      "%g); the largest force is %s, else an external "
                      "torque input: the run diverged", s->time,
                 m->link[m->body[b].root_link].name, fn, tn, dv, dw,
                 s->opt.max_speed, s->opt.max_rate, who);
    return false;
  }
  return true;
}

static bool world_step(scSim *s, scError *err) {
  scSimProfile *p = s->prof;
  double t0 = p ? prof_now() : 0.0;
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind->before) s->kind[k].kind->before(s, s->kind[k].data);
  if (p) prof_lap(&p->before, &t0);
  sc_force_registry_apply(s->forces, s->opt.dt);
  if (p) prof_lap(&p->forces, &t0);
  if (!check_forces(s, err)) {
    // ODE's accumulators keep what was added: clear them.
    for (int b = 0; b < s->model->nbody; ++b)
      if (s->body[b]) {
        dBodySetForce(s->body[b], 0, 0, 0);
        dBodySetTorque(s->body[b], 0, 0, 0);
      }
    return false;
  }
  if (s->opt.quickstep) {
    dWorldSetQuickStepNumIterations(s->world, s->opt.quickstep_iters);
    dWorldQuickStep(s->world, s->opt.dt);
  } else {
    dWorldStep(s->world, s->opt.dt);
  }
  if (!scs_projection_step(s)) {
    sc_error_set(err, "t = %.6g s: out of memory", s->time);
    return false;
  }
  if (p) prof_lap(&p->step, &t0);
  if (!s->settling) update_accelerations(s, s->steps + 1);
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind->after) s->kind[k].kind->after(s, s->kind[k].data);
  if (p) prof_lap(&p->after, &t0);
  return true;
}

bool sc_sim_step(scSim *s, scError *err) {
  if (!world_step(s, err)) return false;
  memset(s->ext_torque, 0, (size_t)s->model->nbody * sizeof *s->ext_torque);
  s->time += s->opt.dt;
  s->steps++;
  return check_state(s, err);
}

// The largest linear [m/s] or angular [rad/s] speed of a moving body, and
// that body (for the message when the model does not settle).
static double max_body_speed(const scSim *s, int *which) {
  double worst = 0.0;
  *which = -1;
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    const dReal *w = dBodyGetAngularVel(s->body[b]);
    double sp = fmax(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
                     sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
    if (!(sp <= worst)) worst = sp, *which = b; // NaN propagates
  }
  return worst;
}

static void settle_hooks(scSim *s, bool begin) {
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind->settle)
      s->kind[k].kind->settle(s, s->kind[k].data, begin);
}

// The settle's own damping: every body's linear and angular velocity
// decays with this time constant [s], at any speed (threshold 0; ODE's
// default leaves speeds under 0.01 undamped, where a settle ends). A free
// rotor (a gearbox shaft in neutral) and a tire's lateral spring (undamped
// at rest) would else creep for seconds. With the SID elements viscous in
// the settle (sc_sid_relax_step) 0.1 s is near the critical damping of the
// global car's slowest mode (1.3 Hz: zeta = 1 / (2 tau omega) = 0.6 from
// this damping alone): startup_flat rests after 2.18 s simulated, against
// 2.98, 2.29, 2.61 and 3.95 s with 0.08, 0.12, 0.15 and 0.3 s (below 0.1 s
// the overdamped motions, decaying at about omega^2 tau, take over;
// docs/architecture.md).
static const double kSettleDampingTime = 0.1;

// Each body's own damping (linear, angular and their thresholds), kept
// while the settle's is on: `saved` holds 4 values a body, or is NULL when
// the settle adds none (no memory: it then relies on the model's).
static double *settle_damping_on(scSim *s) {
  int n = s->model->nbody;
  double *saved = sc_calloc((size_t)(n > 0 ? n : 1), 4 * sizeof *saved);
  if (!saved) return NULL;
  double scale = fmin(0.5, s->opt.dt / kSettleDampingTime);
  for (int b = 0; b < n; ++b) {
    dBodyID id = s->body[b];
    if (!id) continue;
    double *k = saved + 4 * b;
    k[0] = dBodyGetLinearDamping(id);
    k[1] = dBodyGetAngularDamping(id);
    k[2] = dBodyGetLinearDampingThreshold(id);
    k[3] = dBodyGetAngularDampingThreshold(id);
    dBodySetLinearDamping(id, scale);
    dBodySetAngularDamping(id, scale);
    dBodySetLinearDampingThreshold(id, 0);
    dBodySetAngularDampingThreshold(id, 0);
  }
  return saved;
}

static void settle_damping_off(scSim *s, double *saved) {
  if (!saved) return;
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id) continue;
    const double *k = saved + 4 * b;
    dBodySetLinearDamping(id, k[0]);
    dBodySetAngularDamping(id, k[1]);
    dBodySetLinearDampingThreshold(id, k[2]);
    dBodySetAngularDampingThreshold(id, k[3]);
  }
  free(saved);
}

// Each body's linear velocity [m/s], 3 a body.
static void save_velocities(const scSim *s, double *vel) {
  for (int b = 0; b < s->model->nbody; ++b)
    if (s->body[b])
      memcpy(vel + 3 * b, dBodyGetLinearVel(s->body[b]), 3 * sizeof *vel);
}

// The force residual of the step just taken from the velocities `vel`:
// over the moving bodies, m |dv| / dt over m |g| (sc_sim_settle_force_residual).
static double net_force_over_weight(const scSim *s, const double *vel) {
  const double *g = s->opt.gravity;
  double weight_a = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]); // [m/s^2]
  if (!(weight_a > 0.0)) return 0.0; // no weight to compare with
  double worst = 0.0;
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    const dReal *v = dBodyGetLinearVel(s->body[b]);
    const double *v0 = vel + 3 * b;
    double dv[3] = {v[0] - v0[0], v[1] - v0[1], v[2] - v0[2]};
    double a = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) /
               s->opt.dt;
    worst = fmax(worst, a / weight_a);
  }
  return worst;
}

// The settle's step (the run's dt times a factor) and its rule: a chunk
// of kSettleChunk [s] simulated at a time, from a snapshot of the whole
// state; after a chunk in which the fastest body slowed the factor doubles
// (up to kSettleMaxFactor); a chunk that diverges (a step fails, a speed
// no longer finite, or the fastest body kSettleDiverge times as fast as at
// the chunk's start and past 0.01 m/s or rad/s) is stepped back to its
// snapshot and the factor halved, never to grow past it again. Once every
// body is slower than settle_speed the last phase steps at the run's own
// dt: at rest there for 0.1 s, the criterion of a settle at that dt. An
// explicit spring at k dt^2 / m >= 4 diverges (bushing.c): the global car
// diverges at x8 (the differential's side gears), settles at x4. With
// dWorldQuickStep the settle keeps the run's dt (below).
enum { kSettleMaxFactor = 8 };
static const double kSettleChunk = 0.02;
static const double kSettleDiverge = 100.0;

// The settle's damping for a step of dt [s] (settle_damping_on's).
static void settle_damping_step(scSim *s, double dt) {
  double scale = fmin(0.5, dt / kSettleDampingTime);
  for (int b = 0; b < s->model->nbody; ++b)
    if (s->body[b]) {
      dBodySetLinearDamping(s->body[b], scale);
      dBodySetAngularDamping(s->body[b], scale);
    }
}

typedef enum SettleEnd {
  SETTLE_ON,          // not ended yet
  SETTLE_DONE,        // at rest at the run's dt
  SETTLE_DIVERGED,    // a step failed (err set)
  SETTLE_NOT_FINITE,  // a body's speed is no longer finite
  SETTLE_INTERRUPTED, // the monitor said stop (err set)
  SETTLE_BACK,        // a coarse chunk diverged: step back
} SettleEnd;

typedef struct Settle {
  double dt_run;      // the run's dt [s]
  double t;           // simulated time so far [s]
  double next_report; // the monitor's next report [s]
  double speed;       // the fastest body's speed now [m/s or rad/s]
  int fastest;        // that body
  long still, still_needed; // steps at rest at the run's dt, and needed
  double *vel;        // velocities before the last step (the residual)
} Settle;

// One chunk of n steps at s->opt.dt: final says the last phase (at the
// run's dt, counting the steps at rest).
static SettleEnd settle_chunk(scSim *s, Settle *st, long n, bool final,
                              scError *err) {
  double speed0 = st->speed;
  bool coarse = s->opt.dt > st->dt_run;
  for (long k = 0; k < n; ++k) {
    if (final && st->vel && st->still == st->still_needed - 1)
      save_velocities(s, st->vel);
    if (!world_step(s, err)) {
      if (coarse) return SETTLE_BACK;
      sc_error_prefix(err, "the settle diverged");
      return SETTLE_DIVERGED;
    }
    st->t += s->opt.dt;
    st->speed = max_body_speed(s, &st->fastest);
    if (s->settle_monitor && st->t >= st->next_report - 1e-12) {
      st->next_report += 0.01;
      if (!s->settle_monitor(s->settle_user, st->t, st->speed)) {
        sc_error_set(err, "interrupted while settling (t = %.3g s of the "
                          "settle)", st->t);
        return SETTLE_INTERRUPTED;
      }
    }
    if (coarse && !(st->speed <= kSettleDiverge * fmax(speed0, 0.01)))
      return SETTLE_BACK; // NaN too
    if (!isfinite(st->speed)) return SETTLE_NOT_FINITE;
    if (!final) {
      if (st->speed < s->opt.settle_speed) return SETTLE_ON;
      continue;
    }
    st->still = st->speed < s->opt.settle_speed ? st->still + 1 : 0;
    if (st->still >= st->still_needed) return SETTLE_DONE;
  }
  return SETTLE_ON;
}

bool sc_sim_settle(scSim *s, scError *err) {
  // Relaxation until every body is still for 0.1 s of simulated time at
  // the run's dt, with the settle's own damping on every body and its
  // step coarser while that is safe (kSettleMaxFactor's rule above).
  double *own_damping = settle_damping_on(s);
  Settle st = {.dt_run = s->opt.dt, .next_report = 0.01, .fastest = -1};
  st.still_needed = (long)ceil(0.1 / st.dt_run);
  st.vel = sc_calloc((size_t)(s->model->nbody > 0 ? s->model->nbody : 1),
                     3 * sizeof *st.vel);
  st.speed = max_body_speed(s, &st.fastest);
  s->settling = true;
  settle_hooks(s, true);
  // QuickStep's fixed iterations leave a constraint error that grows with
  // the step: three boxes on a slope (tests/cli/state.sh) jitter at
  // 7e-5 m/s on their contacts at a coarser one and never come to rest.
  int factor = 1, cap = s->opt.quickstep ? 1 : kSettleMaxFactor;
  bool final = false;
  SettleEnd end = SETTLE_ON;
  while (end == SETTLE_ON && st.t < s->opt.settle_max_s - 0.5 * st.dt_run) {
    size_t snap_n = 0;
    unsigned char *snap = final ? NULL : scs_snapshot_take(s, &snap_n);
    if (!snap) cap = 1; // no way back: no coarser step
    if (factor > cap) factor = cap;
    s->opt.dt = factor * st.dt_run;
    settle_damping_step(s, s->opt.dt);
    double t0 = st.t, speed0 = st.speed;
    long left = (long)ceil((s->opt.settle_max_s - st.t) / s->opt.dt - 0.5);
    long n = (long)ceil(kSettleChunk / s->opt.dt - 1e-9);
    end = settle_chunk(s, &st, n < left ? n : left, final, err);
    if (end == SETTLE_BACK) {
      err->message[0] = 0;
      if (!scs_snapshot_restore(s, snap, snap_n, err)) {
        end = SETTLE_DIVERGED;
      } else {
        settle_hooks(s, true); // the gears' play off again
        st.t = t0;
        st.next_report = 0.01 * ceil(t0 / 0.01 + 1e-9);
        st.speed = speed0;
        cap = factor = factor / 2;
        end = SETTLE_ON;
      }
    } else if (end == SETTLE_ON && !final) {
      if (st.speed < s->opt.settle_speed) final = true, factor = cap = 1;
      else if (st.speed < speed0) factor *= 2;
    }
    free(snap);
  }
  s->opt.dt = st.dt_run;
  bool settled = end == SETTLE_DONE;
  bool diverged = end == SETTLE_DIVERGED, interrupted = end == SETTLE_INTERRUPTED;
  double speed = st.speed;
  int fastest = st.fastest;
  double *vel = st.vel;
  s->settle_force = settled && vel ? net_force_over_weight(s, vel) : 0.0;
  free(vel);
  settle_damping_off(s, own_damping);
  memset(s->ext_torque, 0, (size_t)s->model->nbody * sizeof *s->ext_torque);
  s->settling = false;
  s->settle_s = st.t;
  s->settle_residual = speed;
  settle_hooks(s, false);
  if (diverged || interrupted) return false;
  if (!settled && !isfinite(speed)) {
    const char *who = fastest >= 0
        ? s->model->link[s->model->body[fastest].root_link].name : "?";
    sc_error_set(err, "the settle diverged: link '%s': its speed is no "
                      "longer finite", who);
    return false;
  }
  if (!settled) {
    const char *who = fastest >= 0
        ? s->model->link[s->model->body[fastest].root_link].name : "?";
    sc_error_set(err, "static equilibrium not found within %g s (link '%s' "
                      "still moves at %.3g m/s or rad/s): the model may have "
                      "a free mechanism or no support. Try: hold what is "
                      "free at t = 0 (brakes, a gear, a clutch in the "
                      "scenario), give link '%s' a joint or a bushing to "
                      "rest on, or start from the assembled pose "
                      "(--no-settle)", s->opt.settle_max_s, who, speed, who);
    return false;
  }
  for (int b = 0; b < s->model->nbody; ++b) {
    if (!s->body[b] || dBodyIsKinematic(s->body[b])) continue;
    dBodySetLinearVel(s->body[b], 0, 0, 0);
    dBodySetAngularVel(s->body[b], 0, 0, 0);
    memset(s->vel_prev[(size_t)b * s->opt.accel_steps], 0,
           sizeof *s->vel_prev * (size_t)s->opt.accel_steps);
    memset(s->acc[b], 0, sizeof s->acc[b]);
  }
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind->settled) s->kind[k].kind->settled(s, s->kind[k].data);
  s->time = 0.0;
  s->steps = 0;
  return true;
}


double sc_sim_time(const scSim *s) { return s->time; }
long sc_sim_steps(const scSim *s) { return s->steps; }
const scModel *sc_sim_model(const scSim *s) { return s->model; }
const scForceRegistry *sc_sim_forces(const scSim *s) { return s->forces; }

scPose sc_sim_link_pose(const scSim *s, int link) {
  return scs_link_world(s, link);
}

void sc_sim_link_poses(const scSim *s, scPose *out) {
  for (int l = 0; l < s->model->nlink; ++l) out[l] = scs_link_world(s, l);
}

void sc_sim_body_motion(const scSim *s, int b, double pos[3], double vel[3],
                        double acc[3]) {
  double p[3], v[3] = {0.0, 0.0, 0.0};
  if (s->body[b]) {
    scs_body_com(s, b, p, v);
  } else {
    scPose zero = scs_body_zero_pose(s, b);
    for (int i = 0; i < 3; ++i) p[i] = zero.p[i];
  }
  for (int i = 0; i < 3; ++i) {
    if (pos) pos[i] = p[i];
    if (vel) vel[i] = v[i];
    if (acc) acc[i] = s->acc[b][i];
  }
}

double sc_sim_body_energy(const scSim *s) {
  double e = 0.0;
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id || dBodyIsKinematic(id)) continue;
    dMass mass;
    dBodyGetMass(id, &mass);
    const dReal *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
    const dReal *p = dBodyGetPosition(id), *R = dBodyGetRotation(id);
    // angular velocity in body axes: R^T w (ODE's R is row-major 3x4)
    double wb[3];
    for (int i = 0; i < 3; ++i)
      wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
    double iw[3];
    for (int i = 0; i < 3; ++i)
      iw[i] = mass.I[i * 4 + 0] * wb[0] + mass.I[i * 4 + 1] * wb[1] +
              mass.I[i * 4 + 2] * wb[2];
    e += 0.5 * mass.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    e += 0.5 * (wb[0] * iw[0] + wb[1] * iw[1] + wb[2] * iw[2]);
    e -= mass.mass * (s->opt.gravity[0] * p[0] + s->opt.gravity[1] * p[1] +
                      s->opt.gravity[2] * p[2]);
  }
  return e;
}

void sc_sim_link_angular_velocity(const scSim *s, int link, double w[3]) {
  dBodyID id = sc_sim_link_body(s, link);
  const dReal *aw = id ? dBodyGetAngularVel(id) : NULL;
  for (int i = 0; i < 3; ++i) w[i] = aw ? aw[i] : 0.0;
}

void sc_sim_angular_momentum(const scSim *s, const double about[3],
                             double L[3]) {
  L[0] = L[1] = L[2] = 0.0;
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id) continue;
    dMass mass;
    dBodyGetMass(id, &mass);
    const dReal *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
    const dReal *p = dBodyGetPosition(id), *R = dBodyGetRotation(id);
    double wb[3], iw[3], r[3]; // R I R^T w, with I in body axes
    for (int i = 0; i < 3; ++i)
      wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
    for (int i = 0; i < 3; ++i)
      iw[i] = mass.I[i * 4 + 0] * wb[0] + mass.I[i * 4 + 1] * wb[1] +
              mass.I[i * 4 + 2] * wb[2];
    for (int i = 0; i < 3; ++i) {
      L[i] += R[i * 4 + 0] * iw[0] + R[i * 4 + 1] * iw[1] + R[i * 4 + 2] * iw[2];
      r[i] = p[i] - about[i];
    }
    L[0] += mass.mass * (r[1] * v[2] - r[2] * v[1]);
    L[1] += mass.mass * (r[2] * v[0] - r[0] * v[2]);
    L[2] += mass.mass * (r[0] * v[1] - r[1] * v[0]);
  }
}
