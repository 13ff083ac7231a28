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

#include "sidcar/sim_engine.h"
#include "sim_internal.h"

struct EngineElement {
  scSim *sim;
  const scEngineDef *def;
  scEngine eng;
  scEngineState st;
  scEngineInputs in;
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
};

static void engine_read(EngineElement *e, double *theta, double *omega) {
  double raw = dJointGetHingeAngle(e->crank);
  double d = raw - e->raw_last;
  d -= 2.0 * M_PI * floor((d + M_PI) / (2.0 * M_PI));
  e->raw_last = raw;
  *theta = e->info.theta + d;
  *omega = dJointGetHingeAngleRate(e->crank);
}

static void engine_apply(void *element, double dt) {
  EngineElement *e = element;
  scSim *s = e->sim;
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

static bool add_probes(scSim *s, EngineElement *e) {
  const char *n = e->def->name;
  char col[128];
  bool ok = true;
#define PROBE(fmt, arg, src)                             \
  do {                                                   \
    snprintf(col, sizeof col, fmt, n, arg);              \
    ok = ok && scs_add_probe(s, col, src);               \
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

bool scs_build_engines(scSim *s, scError *err) {
  const scModel *m = s->model;
  if (m->nengine == 0) return true;
  s->engine = calloc((size_t)m->nengine, sizeof *s->engine);
  if (!s->engine) {
    sc_error_set(err, "out of memory");
    return false;
  }
  s->nengine = m->nengine;
  for (int i = 0; i < m->nengine; ++i) {
    const scEngineDef *d = &m->engine[i];
    EngineElement *e = &s->engine[i];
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
    e->crank_body = scs_link_body(s, cj->child);
    e->block_body = scs_link_body(s, cj->parent);
    if (!e->crank || !e->crank_body) {
      sc_error_set(err, "%s:%d: sidcar:engine '%s': the crank '%s' is not "
                        "a moving hinge", m->path, d->line, d->name,
                   cj->name);
      return false;
    }
    for (int c = 0; c < d->npiston; ++c) {
      e->bore[c] = s->joint_id[d->piston[c]];
      e->piston[c] = scs_link_body(s, m->joint[d->piston[c]].child);
      if (!e->bore[c] || !e->piston[c]) {
        sc_error_set(err, "%s:%d: sidcar:engine '%s': piston joint '%s' is "
                          "not a moving slider", m->path, d->line, d->name,
                     m->joint[d->piston[c]].name);
        return false;
      }
    }
    e->raw_last = dJointGetHingeAngle(e->crank);
    if (sc_force_registry_add(s->forces, d->name, engine_apply, e, NULL, 0,
                              NULL, NULL) < 0 ||
        !add_probes(s, e)) {
      sc_error_set(err, "out of memory");
      return false;
    }
  }
  return true;
}

void scs_free_engines(scSim *s) {
  free(s->engine);
  s->engine = NULL;
  s->nengine = 0;
}

int sc_sim_engine_count(const scSim *s) { return s->nengine; }

int sc_sim_engine_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->nengine; ++i)
    if (strcmp(s->engine[i].def->name, name) == 0) return i;
  return -1;
}

static const char *const kInputs[] = {"starter", "fuel", "throttle",
                                      "governor", "fuel_cmd", "dyno", NULL};

bool sc_sim_engine_input_known(const char *input) {
  for (int i = 0; kInputs[i]; ++i)
    if (strcmp(input, kInputs[i]) == 0) return true;
  return false;
}

bool sc_sim_engine_set(scSim *s, int engine, const char *input, double v) {
  if (engine < 0 || engine >= s->nengine) return false;
  EngineElement *e = &s->engine[engine];
  if (strcmp(input, "starter") == 0) e->in.starter = v > 0.5;
  else if (strcmp(input, "fuel") == 0) e->in.fuel = v > 0.5;
  else if (strcmp(input, "throttle") == 0) e->in.throttle = v;
  else if (strcmp(input, "governor") == 0) e->in.governor = v;
  else if (strcmp(input, "fuel_cmd") == 0) e->in.fuel_cmd = v;
  else if (strcmp(input, "dyno") == 0) e->dyno = v;
  else return false;
  return true;
}

const scSimEngineInfo *sc_sim_engine_info(const scSim *s, int engine) {
  if (engine < 0 || engine >= s->nengine) return NULL;
  return &s->engine[engine].info;
}

const scEngine *sc_sim_engine_model(const scSim *s, int engine) {
  if (engine < 0 || engine >= s->nengine) return NULL;
  return &s->engine[engine].eng;
}
