// sidcar:engine on ODE: reads the crank angle and speed relative to the
// block, asks the engine layer (engine.h) for the cylinder pressures and
// torques, and applies them: each cylinder's gas force on its piston along
// the bore, away from the head, with the reaction on the block on the same
// line (the cylinder head); starter and friction torques on the crank with
// their reactions on the block; a dyno load on the crank reacted by the
// ground. Probes: crank angle, engine speed, pressures, torques, fuel.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/sim_engine.h"
#include "sim_internal.h"

// The inputs of an engine, in the order of their ids (kInputs below).
enum { kStarter, kFuel, kThrottle, kGovernor, kFuelCmd, kDyno, kNumInputs };
static const char *const kInputs[kNumInputs] = {
    "starter", "fuel", "throttle", "governor", "fuel_cmd", "dyno"};

typedef struct EngineElement {
  scSim *sim;
  const scEngineDef *def;
  scEngine eng;
  scEngineState st;
  scEngineInputs in;
  int input0;                // id of its first input (kInputs order)
  double dyno;               // load input [N m], >= 0 brakes the rotation
  dJointID crank;            // hinge: body1 crankshaft, body2 block
  dBodyID crank_body, block_body;
  dJointID bore[SC_ENGINE_MAX_CYL];
  dBodyID piston[SC_ENGINE_MAX_CYL];
  bool holding;              // the crank held while the model settles
  bool have_last;            // last_* valid (a step was applied)
  double raw_last;           // hinge angle at the last read [rad]
  double theta_applied;      // crank angle when the torques were set
  double slider_applied[SC_ENGINE_MAX_CYL];
  double crank_torque_applied[3]; // starter, friction, dyno [N m]
  scSimEngineInfo info;
  // recorded values in the units of their columns
  double rpm, p_bar[SC_ENGINE_MAX_CYL];
} EngineElement;

static void engine_read(EngineElement *e, double *theta, double *omega) {
  double raw = dJointGetHingeAngle(e->crank);
  double d = raw - e->raw_last;
  d -= 2.0 * M_PI * floor((d + M_PI) / (2.0 * M_PI));
  e->raw_last = raw;
  *theta = e->info.theta + d;
  *omega = dJointGetHingeAngleRate(e->crank);
}

// The inputs' values for this step.
static void read_inputs(EngineElement *e) {
  const scSim *s = e->sim;
  e->in.starter = scs_input(s, e->input0 + kStarter) > 0.5;
  e->in.fuel = scs_input(s, e->input0 + kFuel) > 0.5;
  e->in.throttle = scs_input(s, e->input0 + kThrottle);
  e->in.governor = scs_input(s, e->input0 + kGovernor);
  e->in.fuel_cmd = scs_input(s, e->input0 + kFuelCmd);
  e->dyno = scs_input(s, e->input0 + kDyno);
}

static void engine_apply(void *element, double dt) {
  EngineElement *e = element;
  scSim *s = e->sim;
  read_inputs(e);
  // While the model settles (sc_sim_settle runs with world damping) the
  // engine is at rest and applies nothing: the run starts from the
  // mechanism's static equilibrium on its mounts.
  // The crank is held by its static friction then (the mechanism is at a
  // dead centre, an unstable equilibrium under gravity).
  if (dWorldGetLinearDamping(s->world) > 0.0) {
    e->raw_last = dJointGetHingeAngle(e->crank);
    dJointSetHingeParam(e->crank, dParamVel, 0.0);
    dJointSetHingeParam(e->crank, dParamFMax, 1e4);
    e->holding = true;
    return;
  }
  if (e->holding) {
    dJointSetHingeParam(e->crank, dParamFMax, 0.0);
    e->holding = false;
  }
  double theta, omega;
  engine_read(e, &theta, &omega);
  // Work of what was applied over the last step: force x displacement.
  // (The pressures are taken at the step's start angle, as ODE's
  // semi-implicit Euler wants its forces at the start positions: the
  // motoring energy then balances with the gas springs' potential to 0.1%;
  // mid-step angles were tried and lost 2%.)
  if (e->have_last) {
    double dth = theta - e->theta_applied;
    e->info.starter_work += e->crank_torque_applied[0] * dth;
    e->info.friction_work += e->crank_torque_applied[1] * dth;
    e->info.dyno_work += e->crank_torque_applied[2] * dth;
    for (int c = 0; c < e->def->npiston; ++c) {
      double x = dJointGetSliderPosition(e->bore[c]);
      // the gas pushes the piston towards the crank (-axis)
      e->info.gas_work += -e->info.out.force[c] * (x - e->slider_applied[c]);
    }
  }
  e->info.theta = theta;
  e->info.omega = omega;
  long fired_before = e->st.firings;
  sc_engine_update(&e->eng, &e->st, &e->in, theta, omega, dt, &e->info.out);
  if (e->st.firings > fired_before && e->info.first_firing_t < 0)
    e->info.first_firing_t = s->time;
  e->info.firings = e->st.firings;
  const scEngineOutputs *o = &e->info.out;
  // Gas forces: on the piston along -axis (the joint axis points from the
  // crank to the head), on the block along +axis through the piston's
  // centre, so the pair has no moment.
  for (int c = 0; c < e->def->npiston; ++c) {
    dVector3 a;
    dJointGetSliderAxis(e->bore[c], a);
    const dReal *pos = dBodyGetPosition(e->piston[c]);
    double f = o->force[c];
    dBodyAddForce(e->piston[c], -f * a[0], -f * a[1], -f * a[2]);
    if (e->block_body)
      dBodyAddForceAtPos(e->block_body, f * a[0], f * a[1], f * a[2], pos[0],
                         pos[1], pos[2]);
    e->slider_applied[c] = dJointGetSliderPosition(e->bore[c]);
    e->p_bar[c] = o->p[c] * 1e-5;
  }
  double dyno = 0.0;
  if (e->dyno != 0.0) dyno = -e->dyno * tanh(omega / 2.0);
  e->info.dyno_torque = dyno;
  dVector3 ax;
  dJointGetHingeAxis(e->crank, ax);
  double internal = o->starter_torque + o->friction_torque;
  double tc = internal + dyno;
  dBodyAddTorque(e->crank_body, tc * ax[0], tc * ax[1], tc * ax[2]);
  if (e->block_body)
    dBodyAddTorque(e->block_body, -internal * ax[0], -internal * ax[1],
                   -internal * ax[2]);
  e->crank_torque_applied[0] = o->starter_torque;
  e->crank_torque_applied[1] = o->friction_torque;
  e->crank_torque_applied[2] = dyno;
  e->theta_applied = theta;
  e->have_last = true;
  e->rpm = omega * 30.0 / M_PI;
}

static bool add_probes(scSim *s, EngineElement *e, scError *err) {
  const char *n = e->def->name;
  char col[128];
  bool ok = true;
#define PROBE(fmt, arg, src)                             \
  do {                                                   \
    snprintf(col, sizeof col, fmt, n, arg);              \
    ok = ok && sc_sim_add_probe(s, col, src, err);       \
  } while (0)
  PROBE("%s.crank_angle[rad]%s", "", &e->info.theta);
  PROBE("%s.engine_speed[rpm]%s", "", &e->rpm);
  for (int c = 0; c < e->def->npiston; ++c)
    PROBE("%s.p%d[bar]", c + 1, &e->p_bar[c]);
  PROBE("%s.gas_torque[N*m]%s", "", &e->info.out.gas_torque);
  PROBE("%s.starter_torque[N*m]%s", "", &e->info.out.starter_torque);
  PROBE("%s.friction_torque[N*m]%s", "", &e->info.out.friction_torque);
  PROBE("%s.dyno_torque[N*m]%s", "", &e->info.dyno_torque);
  PROBE("%s.fuel[-]%s", "", &e->info.out.fuel);
#undef PROBE
  return ok;
}

// Inputs <engine>.starter ... (kInputs), the first engine's also without
// the prefix; ranges as sidcar/sim_engine.h gives them.
static bool add_inputs(scSim *s, EngineElement *e, bool first, scError *err) {
  static const double kHi[kNumInputs] = {1, 1, 1, 1, 1, HUGE_VAL};
  static const char *const kUnit[kNumInputs] = {"-", "-", "-", "-", "-",
                                                "N*m"};
  for (int k = 0; k < kNumInputs; ++k) {
    char name[160];
    snprintf(name, sizeof name, "%.100s.%s", e->def->name, kInputs[k]);
    scSimInputDef def = {.name = name, .alias = first ? kInputs[k] : NULL,
                         .unit = kUnit[k], .lo = 0.0, .hi = kHi[k],
                         .start = k == kGovernor ? 1.0 : 0.0};
    int id = sc_sim_add_input(s, &def, err);
    if (id < 0) return false;
    if (k == 0) e->input0 = id;
  }
  return true;
}

typedef struct Engines {
  EngineElement *e;
  int n;
} Engines;

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  Engines *k = sc_calloc(1, sizeof *k);
  *data = k;
  if (k) k->e = sc_calloc((size_t)m->nengine, sizeof *k->e);
  if (!k || !k->e) {
    sc_error_set(err, "out of memory");
    return false;
  }
  k->n = m->nengine;
  for (int i = 0; i < m->nengine; ++i) {
    const scEngineDef *d = &m->engine[i];
    EngineElement *e = &k->e[i];
    e->sim = s;
    e->def = d;
    const char *why = "";
    if (!sc_engine_init(&e->eng, &d->params, &why)) {
      sc_error_set(err, "%s:%d: sidcar:engine '%s': %s", m->path, d->line,
                   d->name, why);
      return false;
    }
    sc_engine_state_reset(&e->st);
    e->in.governor = 1.0;
    e->info.first_firing_t = -1.0;
    e->crank = s->joint_id[d->crank];
    const scJoint *cj = &m->joint[d->crank];
    e->crank_body = sc_sim_link_body(s, cj->child);
    e->block_body = sc_sim_link_body(s, cj->parent);
    if (!e->crank || !e->crank_body) {
      sc_error_set(err, "%s:%d: sidcar:engine '%s': the crank '%s' is not "
                        "a moving hinge", m->path, d->line, d->name,
                   cj->name);
      return false;
    }
    for (int c = 0; c < d->npiston; ++c) {
      e->bore[c] = s->joint_id[d->piston[c]];
      e->piston[c] = sc_sim_link_body(s, m->joint[d->piston[c]].child);
      if (!e->bore[c] || !e->piston[c]) {
        sc_error_set(err, "%s:%d: sidcar:engine '%s': piston joint '%s' is "
                          "not a moving slider", m->path, d->line, d->name,
                     m->joint[d->piston[c]].name);
        return false;
      }
    }
    e->raw_last = dJointGetHingeAngle(e->crank);
    if (!add_inputs(s, e, i == 0, err) ||
        !sc_sim_add_force(s, d->name, engine_apply, e, NULL, 0, NULL, NULL,
                          err) ||
        !add_probes(s, e, err))
      return false;
  }
  return true;
}

static void destroy(scSim *s, void *data) {
  (void)s;
  Engines *k = data;
  if (!k) return;
  free(k->e);
  free(k);
}

const scSimKind sc_kind_engine = {.name = "engine", .build = build,
                                  .destroy = destroy};

static EngineElement *engine(const scSim *s, int i) {
  Engines *k = sc_sim_kind_data(s, &sc_kind_engine);
  return (k && i >= 0 && i < k->n) ? &k->e[i] : NULL;
}

int sc_sim_engine_count(const scSim *s) { return s->model->nengine; }

int sc_sim_engine_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nengine; ++i)
    if (strcmp(s->model->engine[i].name, name) == 0) return i;
  return -1;
}

int sc_sim_engine_input(const scSim *s, int i, const char *input) {
  const EngineElement *e = engine(s, i);
  for (int k = 0; e && k < kNumInputs; ++k)
    if (strcmp(input, kInputs[k]) == 0) return e->input0 + k;
  return -1;
}

const scSimEngineInfo *sc_sim_engine_info(const scSim *s, int i) {
  const EngineElement *e = engine(s, i);
  return e ? &e->info : NULL;
}

const scEngine *sc_sim_engine_model(const scSim *s, int i) {
  const EngineElement *e = engine(s, i);
  return e ? &e->eng : NULL;
}
