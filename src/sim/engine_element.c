// sidcar:engine at run time: the ODE engine element (sidcar/ode_engine.h:
// gas forces, starter, friction, governor, dyno) on the crank hinge and
// piston sliders of the model, held while the model settles. Inputs
// <engine>.starter ... (the first engine's also without the prefix);
// probes: crank angle, engine speed, pressures, torques, fuel.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sidcar/ode_engine_reduced.h"
#include "sidcar/sim_engine.h"
#include "sim_internal.h"

// The inputs of an engine, in the order of their ids.
enum { kStarter, kFuel, kThrottle, kGovernor, kFuelCmd, kDyno, kNumInputs };
static const char *const kInputs[kNumInputs] = {
    "starter", "fuel", "throttle", "governor", "fuel_cmd", "dyno"};

typedef struct EngineElement {
  scSim *sim;
  const scEngineDef *def;
  scOdeEngine ode;           // the element on the ODE bodies (ode_engine.h)
  bool reduced;              // model="reduced": red carries the pistons
  scOdeEngineReduced red;    // and con-rods (ode_engine_reduced.h)
  int input0;                // id of its first input (kInputs order)
  // recorded values in the units of their columns
  double rpm, p_bar[SC_ENGINE_MAX_CYL];
} EngineElement;

typedef struct Engines {
  EngineElement *e;
  int n;
} Engines;

// The inputs' values for this step.
static void read_inputs(EngineElement *e) {
  const scSim *s = e->sim;
  scEngineInputs *in = &e->ode.in;
  in->starter = scs_input(s, e->input0 + kStarter) > 0.5;
  in->fuel = scs_input(s, e->input0 + kFuel) > 0.5;
  in->throttle = scs_input(s, e->input0 + kThrottle);
  in->governor = scs_input(s, e->input0 + kGovernor);
  in->fuel_cmd = scs_input(s, e->input0 + kFuelCmd);
  e->ode.dyno = scs_input(s, e->input0 + kDyno);
}

static void engine_apply(void *element, double dt) {
  EngineElement *e = element;
  read_inputs(e);
  sc_ode_engine_apply(&e->ode, dt, e->sim->time);
  if (e->reduced) {
    sc_ode_engine_reduced_apply(&e->red, e->ode.info.out.force, dt,
                                !e->ode.holding);
    e->ode.info.gas_work = e->red.gas_work;
  }
  if (e->ode.holding) return; // the model settles: nothing applied
  for (int c = 0; c < e->def->npiston; ++c)
    e->p_bar[c] = e->ode.info.out.p[c] * 1e-5;
  e->rpm = e->ode.info.omega * 30.0 / M_PI;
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

// World point or vector to the block body's frame.
static void point_in(dBodyID b, const double w[3], double out[3]) {
  dVector3 v;
  dBodyGetPosRelPoint(b, w[0], w[1], w[2], v);
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
static void vector_in(dBodyID b, const double w[3], double out[3]) {
  dVector3 v;
  dBodyVectorFromWorld(b, w[0], w[1], w[2], v);
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

// An ODE body's orientation and its rotation matrix as doubles.
static void body_q(dBodyID b, double q[4]) {
  const dReal *dq = dBodyGetQuaternion(b);
  for (int i = 0; i < 4; ++i) q[i] = dq[i];
}

// model="reduced": each cylinder's slider-crank in the block body's frame,
// read from the model at the zero configuration (the bodies are there at
// build): crank axis, crank pin (the con-rod's hinge), piston pin (the
// loop), bore (the slider's axis), the parts' centres of mass, masses and
// the con-rod's inertia in the block's axes.
static bool build_reduced(scSim *s, EngineElement *e, dJointID crank,
                          scError *err) {
  const scModel *m = s->model;
  const scEngineDef *d = e->def;
  dBodyID block = dJointGetBody(crank, 1);
  if (!block) {
    sc_error_set(err, "%s:%d: sidcar:engine '%s' model=\"reduced\": the "
                      "crank turns in the world; the block must be a body",
                 m->path, d->line, d->name);
    return false;
  }
  scReducedCylinder cyl[SC_ENGINE_MAX_CYL];
  memset(cyl, 0, sizeof cyl);
  double qb[4], qbc[4];
  body_q(block, qb);
  sc_quat_conj(qb, qbc);
  dVector3 anchor, axis;
  dJointGetHingeAnchor(crank, anchor);
  dJointGetHingeAxis(crank, axis);
  for (int c = 0; c < d->npiston; ++c) {
    scReducedCylinder *cy = &cyl[c];
    scSliderCrank *g = &cy->geom;
    point_in(block, (double[3]){anchor[0], anchor[1], anchor[2]},
             g->axis_point);
    vector_in(block, (double[3]){axis[0], axis[1], axis[2]}, g->axis);
    const scJoint *rj = &m->joint[d->rod_joint[c]];
    point_in(block, s->link_zero[rj->child].p, g->pin0);
    const scLoopJoint *lp = &m->loop[d->pin_loop[c]];
    scPose pin = sc_pose_mul(&s->link_zero[lp->link1], &lp->frame1);
    point_in(block, pin.p, g->gudgeon0);
    const scJoint *bj = &m->joint[d->piston[c]];
    double bore[3];
    sc_quat_rotate(s->link_zero[bj->child].q, bj->axis, bore);
    vector_in(block, bore, g->bore);
    int pb = m->link[bj->child].body, rb = m->link[rj->child].body;
    cy->piston_body = s->body[pb];
    cy->rod_body = s->body[rb];
    const dReal *pp = dBodyGetPosition(s->body[pb]);
    const dReal *rp = dBodyGetPosition(s->body[rb]);
    point_in(block, (double[3]){pp[0], pp[1], pp[2]}, g->piston_com0);
    point_in(block, (double[3]){rp[0], rp[1], rp[2]}, g->rod_com0);
    cy->piston_mass = m->body[pb].mass;
    cy->rod_mass = m->body[rb].mass;
    double q[4];
    body_q(s->body[pb], q);
    sc_quat_mul(qbc, q, cy->piston_q0);
    body_q(s->body[rb], q);
    sc_quat_mul(qbc, q, cy->rod_q0);
    // I in the block's axes: Q I Q^T, Q the rod's axes in the block's
    double Q[9];
    sc_quat_to_matrix(cy->rod_q0, Q);
    const double *v = m->body[rb].inertia;
    double I[9] = {v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double sum = 0.0;
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)
            sum += Q[3 * i + k] * I[3 * k + l] * Q[3 * j + l];
        cy->rod_inertia[3 * i + j] = sum;
      }
  }
  if (!sc_ode_engine_reduced_init(&e->red, crank, cyl, d->npiston, err)) {
    char where[512];
    snprintf(where, sizeof where, "%s:%d: sidcar:engine '%s'", m->path,
             d->line, d->name);
    sc_error_prefix(err, where);
    return false;
  }
  e->reduced = true;
  return true;
}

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
    dJointID crank = s->joint_id[d->crank];
    const scJoint *cj = &m->joint[d->crank];
    if (!crank || !sc_sim_link_body(s, cj->child)) {
      sc_error_set(err, "%s:%d: sidcar:engine '%s': the crank '%s' is not "
                        "a moving hinge", m->path, d->line, d->name,
                   cj->name);
      return false;
    }
    dJointID bore[SC_ENGINE_MAX_CYL];
    for (int c = 0; !d->reduced && c < d->npiston; ++c) {
      bore[c] = s->joint_id[d->piston[c]];
      if (!bore[c] || !sc_sim_link_body(s, m->joint[d->piston[c]].child)) {
        sc_error_set(err, "%s:%d: sidcar:engine '%s': piston joint '%s' is "
                          "not a moving slider", m->path, d->line, d->name,
                     m->joint[d->piston[c]].name);
        return false;
      }
    }
    bool ok = d->reduced
                  ? sc_ode_engine_init_crank(&e->ode, &d->params, crank, err)
                  : sc_ode_engine_init(&e->ode, &d->params, crank, bore, err);
    if (!ok) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:engine '%s'", m->path,
               d->line, d->name);
      sc_error_prefix(err, where);
      return false;
    }
    if (d->reduced && !build_reduced(s, e, crank, err)) return false;
    if (!add_inputs(s, e, i == 0, err) ||
        !sc_sim_add_force(s, d->name, engine_apply, e, NULL, 0, NULL, NULL,
                          err) ||
        !add_probes(s, e, err))
      return false;
  }
  return true;
}

// The crank is held while the model settles (the mechanism rests at a
// dead centre, an unstable equilibrium under gravity).
static void settle(scSim *s, void *data, bool begin) {
  (void)s;
  Engines *k = data;
  for (int i = 0; i < k->n; ++i) sc_ode_engine_hold(&k->e[i].ode, begin);
}

static void destroy(scSim *s, void *data) {
  (void)s;
  Engines *k = data;
  if (!k) return;
  free(k->e);
  free(k);
}

// Every member of scEngineState and scEngineInputs (sidcar/engine.h), one
// by one: no padding bytes in the file.
#define ENGINE_STATE_FIELDS(X)                                              \
  X(st.q) X(st.phase_prev) X(st.started) X(st.gov_int) X(st.fuel)          \
  X(st.firings) X(st.first_firing_theta) X(st.fired) X(in.starter)         \
  X(in.fuel) X(in.throttle) X(in.governor) X(in.fuel_cmd)
#if defined(__LP64__) // the sizes on 64-bit Linux: a member added fails
_Static_assert(sizeof(scEngineState) == 176 && sizeof(scEngineInputs) == 32,
               "scEngineState or scEngineInputs changed: update "
               "ENGINE_STATE_FIELDS");
#endif

// The run state (sidcar/sim_state.h): the cycle's state (trapped charges,
// governor, firings), the inputs read, what the last step applied, and
// the recorded values.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  (void)s;
  Engines *k = data;
  for (int i = 0; i < k->n; ++i) {
    const EngineElement *e = &k->e[i];
#define PUT_FIELD(f) SC_STATE_PUT(w, e->ode.f);
    ENGINE_STATE_FIELDS(PUT_FIELD)
#undef PUT_FIELD
    SC_STATE_PUT(w, e->ode.dyno);
    SC_STATE_PUT(w, e->ode.holding);
    SC_STATE_PUT(w, e->ode.have_last);
    SC_STATE_PUT(w, e->ode.raw_last);
    SC_STATE_PUT(w, e->ode.theta_applied);
    SC_STATE_PUT(w, e->ode.slider_applied);
    SC_STATE_PUT(w, e->ode.crank_torque_applied);
    SC_STATE_PUT(w, e->ode.info);
    SC_STATE_PUT(w, e->rpm);
    SC_STATE_PUT(w, e->p_bar);
    if (e->reduced) {
      SC_STATE_PUT(w, e->red.have_last);
      SC_STATE_PUT(w, e->red.omega_last);
      SC_STATE_PUT(w, e->red.w_last);
      SC_STATE_PUT(w, e->red.slide);
      SC_STATE_PUT(w, e->red.gas_applied);
      SC_STATE_PUT(w, e->red.gas_work);
    }
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  (void)s;
  Engines *k = data;
  bool ok = true;
  for (int i = 0; i < k->n; ++i) {
    EngineElement *e = &k->e[i];
#define GET_FIELD(f) ok = ok && SC_STATE_GET(r, e->ode.f);
    ENGINE_STATE_FIELDS(GET_FIELD)
#undef GET_FIELD
    ok = ok && SC_STATE_GET(r, e->ode.dyno) && SC_STATE_GET(r, e->ode.holding) &&
         SC_STATE_GET(r, e->ode.have_last) &&
         SC_STATE_GET(r, e->ode.raw_last) &&
         SC_STATE_GET(r, e->ode.theta_applied) &&
         SC_STATE_GET(r, e->ode.slider_applied) &&
         SC_STATE_GET(r, e->ode.crank_torque_applied) &&
         SC_STATE_GET(r, e->ode.info) && SC_STATE_GET(r, e->rpm) &&
         SC_STATE_GET(r, e->p_bar);
    if (e->reduced)
      ok = ok && SC_STATE_GET(r, e->red.have_last) &&
           SC_STATE_GET(r, e->red.omega_last) &&
           SC_STATE_GET(r, e->red.w_last) && SC_STATE_GET(r, e->red.slide) &&
           SC_STATE_GET(r, e->red.gas_applied) &&
           SC_STATE_GET(r, e->red.gas_work);
  }
  return ok;
}

// Velocities were set (sc_sim_roll, sc_sim_spin): the recorded engine
// speed follows at once, for the row at t = 0.
static void restart(scSim *s, void *data) {
  Engines *k = data;
  for (int i = 0; i < k->n; ++i) {
    dJointID crank = s->joint_id[k->e[i].def->crank];
    if (crank && dJointGetType(crank) == dJointTypeHinge)
      k->e[i].rpm = dJointGetHingeAngleRate(crank) * 30.0 / M_PI;
  }
}

const scSimKind sc_kind_engine = {.name = "engine", .build = build,
                                  .settle = settle, .restart = restart,
                                  .destroy = destroy,
    .save = save_state, .load = load_state};

static EngineElement *engine(const scSim *s, int i) {
  Engines *k = sc_sim_kind_data(s, &sc_kind_engine);
  return (k && i >= 0 && i < k->n) ? &k->e[i] : NULL;
}

const double *scs_engine_crank_added_inertia(const scSim *s,
                                            int crank_joint) {
  Engines *k = sc_sim_kind_data(s, &sc_kind_engine);
  for (int i = 0; k && i < k->n; ++i)
    if (k->e[i].reduced && k->e[i].def->crank == crank_joint)
      return &k->e[i].red.inertia;
  return NULL;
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
  return e ? &e->ode.info : NULL;
}

const scEngine *sc_sim_engine_model(const scSim *s, int i) {
  const EngineElement *e = engine(s, i);
  return e ? &e->ode.eng : NULL;
}
