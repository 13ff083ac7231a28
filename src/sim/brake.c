// sidcar:brake at run time: the clutch's ODE face (sidcar/clutch.h) with
// body 1 the hinge's parent (0 for the world) and body 2 its child, and
// capacity = input x torque_max; the input (0..1, default 0: released) is
// the run's `brake` or `brake.<name>`. A released brake's motor is
// disabled, so it adds no constraint row. docs/urdf-extensions.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct BrakeElement {
  const scSim *sim;
  const scBrake *def;
  scOdeClutch ode;
  int input;     // input id brake.<name> [-], 0..1
  // recorded, the child's view: its rate relative to the parent and the
  // torque it receives, about the axis
  double slip;   // [rad/s]
  double torque; // [N m]
  double locked; // 1 or 0
} BrakeElement;

static void brake_before(void *element, double dt) {
  (void)dt;
  BrakeElement *b = element;
  sc_ode_clutch_before_step(&b->ode,
                            scs_input(b->sim, b->input) * b->def->torque_max);
}

static void brake_record(BrakeElement *b) {
  b->slip = -b->ode.state.slip;
  b->torque = b->ode.state.torque;
  b->locked = b->ode.state.locked;
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  BrakeElement *e = scs_kind_array(data, m->nbrake, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->nbrake; ++i) {
    const scBrake *d = &m->brake[i];
    BrakeElement *b = &e[i];
    b->sim = s;
    b->def = d;
    const scJoint *j = &m->joint[d->joint];
    if (!s->joint_id[d->joint]) {
      sc_error_set(err, "%s:%d: brake '%s': joint '%s' is not simulated as "
                   "a hinge (driven?)", m->path, d->line, d->name, j->name);
      return false;
    }
    dBodyID b1 = sc_sim_link_body(s, j->parent);
    dBodyID b2 = sc_sim_link_body(s, j->child);
    scPose cw = scs_link_world(s, j->child);
    double axis[3];
    sc_quat_rotate(cw.q, j->axis, axis);
    const char *why = "";
    if (!sc_ode_clutch_init(&b->ode, s->world, b1, b2, axis, d->lock_speed,
                            &why)) {
      sc_error_set(err, "%s:%d: brake '%s': %s", m->path, d->line, d->name,
                   why);
      return false;
    }
    // A held wheel creeps at cfm x torque (ODE's 1e-10 gives 1.2e-7 rad/s
    // at 1200 N m): the motor row alone gets no softness.
    dJointSetAMotorParam(b->ode.motor, dParamCFM, 0.0);
    brake_record(b);
    char in[160];
    snprintf(in, sizeof in, "brake.%.120s", d->name);
    scSimInputDef def = {.name = in, .unit = "-", .lo = 0.0, .hi = 1.0};
    if ((b->input = sc_sim_add_input(s, &def, err)) < 0 ||
        !sc_sim_add_force(s, d->name, brake_before, b, NULL, 0, NULL, NULL,
                          err))
      return false;
    static const char *const what[] = {"torque[N*m]", "slip[rad/s]",
                                       "locked[-]"};
    const double *src[] = {&b->torque, &b->slip, &b->locked};
    if (!sc_sim_add_probes(s, d->name, what, src, 3, err)) return false;
  }
  return true;
}

static void after(scSim *s, void *data) {
  BrakeElement *e = data;
  for (int i = 0; i < s->model->nbrake; ++i) {
    sc_ode_clutch_after_step(&e[i].ode, s->opt.dt);
    brake_record(&e[i]);
  }
}

// Work from zero, no torque yet, slip from the rates now (after the
// settle, and after sc_sim_spin set the rates).
static void refresh(scSim *s, void *data) {
  BrakeElement *e = data;
  for (int i = 0; i < s->model->nbrake; ++i) {
    scOdeClutch *c = &e[i].ode;
    c->state.dissipated = 0.0;
    c->state.torque = 0.0;
    sc_ode_clutch_rates(c, &c->state.w1, &c->state.w2);
    c->state.slip = c->state.w1 - c->state.w2;
    c->state.locked = fabs(c->state.slip) <= c->lock_speed ? 1.0 : 0.0;
    brake_record(&e[i]);
  }
}

// The run state (sidcar/sim_state.h): as a clutch's, and the recorded
// values.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  BrakeElement *e = data;
  for (int i = 0; i < s->model->nbrake; ++i) {
    SC_STATE_PUT(w, e[i].ode.fb);
    SC_STATE_PUT(w, e[i].ode.slip_begin);
    SC_STATE_PUT(w, e[i].ode.state);
    SC_STATE_PUT(w, e[i].slip);
    SC_STATE_PUT(w, e[i].torque);
    SC_STATE_PUT(w, e[i].locked);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  BrakeElement *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->nbrake; ++i)
    ok = ok && SC_STATE_GET(r, e[i].ode.fb) &&
         SC_STATE_GET(r, e[i].ode.slip_begin) &&
         SC_STATE_GET(r, e[i].ode.state) && SC_STATE_GET(r, e[i].slip) &&
         SC_STATE_GET(r, e[i].torque) && SC_STATE_GET(r, e[i].locked);
  return ok;
}

const scSimKind sc_kind_brake = {.name = "brake", .build = build,
                                 .after = after, .settled = refresh,
                                 .restart = refresh, .destroy = scs_kind_free,
    .save = save_state, .load = load_state};

int sc_sim_brake_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nbrake; ++i)
    if (strcmp(s->model->brake[i].name, name) == 0) return i;
  return -1;
}

const scClutchState *sc_sim_brake_state(const scSim *s, int i) {
  const BrakeElement *e = sc_sim_kind_data(s, &sc_kind_brake);
  if (!e || i < 0 || i >= s->model->nbrake) return NULL;
  return &e[i].ode.state;
}
