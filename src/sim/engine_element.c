// sidcar:engine at run time: the ODE engine element (sidcar/ode_engine.h:
// gas forces, starter, friction, governor, dyno) on the crank hinge and
// piston sliders of the model, held while the model settles. Probes: crank
// angle, engine speed, pressures, torques, fuel.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/sim_engine.h"
#include "sim_internal.h"

struct EngineElement {
  scSim *sim;
  const scEngineDef *def;
  scOdeEngine ode;           // the element on the ODE bodies (ode_engine.h)
  // recorded values in the units of their columns
  double rpm, p_bar[SC_ENGINE_MAX_CYL];
};

static void engine_apply(void *element, double dt) {
  EngineElement *e = element;
  sc_ode_engine_apply(&e->ode, dt, e->sim->time);
  if (e->ode.holding) return; // the model settles: nothing applied
  for (int c = 0; c < e->def->npiston; ++c)
    e->p_bar[c] = e->ode.info.out.p[c] * 1e-5;
  e->rpm = e->ode.info.omega * 30.0 / M_PI;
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
  PROBE("%s.crank_angle[rad]%s", "", &e->ode.info.theta);
  PROBE("%s.engine_speed[rpm]%s", "", &e->rpm);
  for (int c = 0; c < e->def->npiston; ++c)
    PROBE("%s.p%d[bar]", c + 1, &e->p_bar[c]);
  PROBE("%s.gas_torque[N*m]%s", "", &e->ode.info.out.gas_torque);
  PROBE("%s.starter_torque[N*m]%s", "", &e->ode.info.out.starter_torque);
  PROBE("%s.friction_torque[N*m]%s", "", &e->ode.info.out.friction_torque);
  PROBE("%s.dyno_torque[N*m]%s", "", &e->ode.info.dyno_torque);
  PROBE("%s.fuel[-]%s", "", &e->ode.info.out.fuel);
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
    dJointID crank = s->joint_id[d->crank];
    const scJoint *cj = &m->joint[d->crank];
    if (!crank || !scs_link_body(s, cj->child)) {
      sc_error_set(err, "%s:%d: sidcar:engine '%s': the crank '%s' is not "
                        "a moving hinge", m->path, d->line, d->name,
                   cj->name);
      return false;
    }
    dJointID bore[SC_ENGINE_MAX_CYL];
    for (int c = 0; c < d->npiston; ++c) {
      bore[c] = s->joint_id[d->piston[c]];
      if (!bore[c] || !scs_link_body(s, m->joint[d->piston[c]].child)) {
        sc_error_set(err, "%s:%d: sidcar:engine '%s': piston joint '%s' is "
                          "not a moving slider", m->path, d->line, d->name,
                     m->joint[d->piston[c]].name);
        return false;
      }
    }
    if (!sc_ode_engine_init(&e->ode, &d->params, crank, bore, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:engine '%s'", m->path,
               d->line, d->name);
      sc_error_prefix(err, where);
      return false;
    }
    if (sc_force_registry_add(s->forces, d->name, engine_apply, e, NULL, 0,
                              NULL, NULL) < 0 ||
        !add_probes(s, e)) {
      sc_error_set(err, "out of memory");
      return false;
    }
  }
  return true;
}

void scs_engines_hold(scSim *s, bool hold) {
  for (int i = 0; i < s->nengine; ++i)
    sc_ode_engine_hold(&s->engine[i].ode, hold);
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
  if (strcmp(input, "starter") == 0) e->ode.in.starter = v > 0.5;
  else if (strcmp(input, "fuel") == 0) e->ode.in.fuel = v > 0.5;
  else if (strcmp(input, "throttle") == 0) e->ode.in.throttle = v;
  else if (strcmp(input, "governor") == 0) e->ode.in.governor = v;
  else if (strcmp(input, "fuel_cmd") == 0) e->ode.in.fuel_cmd = v;
  else if (strcmp(input, "dyno") == 0) e->ode.dyno = v;
  else return false;
  return true;
}

const scSimEngineInfo *sc_sim_engine_info(const scSim *s, int engine) {
  if (engine < 0 || engine >= s->nengine) return NULL;
  return &s->engine[engine].ode.info;
}

const scEngine *sc_sim_engine_model(const scSim *s, int engine) {
  if (engine < 0 || engine >= s->nengine) return NULL;
  return &s->engine[engine].ode.eng;
}
