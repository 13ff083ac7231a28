// sidcar:clutch at run time: the ODE face (sidcar/clutch.h) between the
// child bodies of the two hinges, with capacity = engagement x surfaces x
// mu x clamp_force x radius; the engagement (0..1, default 1) is the run's
// input clutch.<name>. docs/clutch.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct ClutchElement {
  const scSim *sim;
  const scClutch *def;
  scOdeClutch ode;
  int engagement_in; // input id: engagement [-], 0..1
  double max_capacity; // [N m], fully engaged
} ClutchElement;

static double capacity(const ClutchElement *c) {
  return scs_input(c->sim, c->engagement_in) * c->max_capacity;
}

static void clutch_before(void *element, double dt) {
  (void)dt;
  ClutchElement *c = element;
  sc_ode_clutch_before_step(&c->ode, capacity(c));
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  ClutchElement *e = scs_kind_array(data, m->nclutch, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->nclutch; ++i) {
    const scClutch *d = &m->clutch[i];
    ClutchElement *c = &e[i];
    c->sim = s;
    c->def = d;
    c->max_capacity = d->surfaces * d->mu * d->clamp_force * d->radius;
    const scJoint *j1 = &m->joint[d->joint1], *j2 = &m->joint[d->joint2];
    dBodyID b1 = sc_sim_link_body(s, j1->child);
    dBodyID b2 = sc_sim_link_body(s, j2->child);
    const scPose *cw = &s->link_zero[j1->child];
    double axis[3];
    sc_quat_rotate(cw->q, j1->axis, axis);
    // The bodies may have moved (a settled model): take the axis with body 1.
    if (b1) {
      scPose now = scs_link_world(s, j1->child);
      sc_quat_rotate(now.q, j1->axis, axis);
    }
    const char *why = "";
    if (!sc_ode_clutch_init(&c->ode, s->world, b1, b2, axis, d->lock_speed,
                            &why)) {
      sc_error_set(err, "%s:%d: clutch '%s': %s", m->path, d->line, d->name,
                   why);
      return false;
    }
    char in[160];
    snprintf(in, sizeof in, "clutch.%.120s", d->name);
    scSimInputDef def = {.name = in, .unit = "-", .lo = 0.0, .hi = 1.0,
                         .start = 1.0};
    if ((c->engagement_in = sc_sim_add_input(s, &def, err)) < 0 ||
        !sc_sim_add_force(s, d->name, clutch_before, c, NULL, 0, NULL, NULL,
                          err))
      return false;
    const scClutchState *st = &c->ode.state;
    static const char *const what[] = {
        "slip[rad/s]", "torque[N*m]", "locked[-]", "capacity[N*m]",
        "dissipated[J]"};
    const double *src[] = {&st->slip, &st->torque, &st->locked,
                           &st->capacity, &st->dissipated};
    if (!sc_sim_add_probes(s, d->name, what, src, 5, err)) return false;
  }
  return true;
}

static void after(scSim *s, void *data) {
  ClutchElement *e = data;
  for (int i = 0; i < s->model->nclutch; ++i)
    sc_ode_clutch_after_step(&e[i].ode, s->opt.dt);
}

// Friction work from zero, slip from the rates now (after the settle, and
// after sc_sim_spin set the rates).
static void refresh(scSim *s, void *data) {
  ClutchElement *e = data;
  for (int i = 0; i < s->model->nclutch; ++i) {
    scOdeClutch *c = &e[i].ode;
    c->state.dissipated = 0.0;
    sc_ode_clutch_rates(c, &c->state.w1, &c->state.w2);
    c->state.slip = c->state.w1 - c->state.w2;
    c->state.locked = fabs(c->state.slip) <= c->lock_speed ? 1.0 : 0.0;
  }
}

// The run state (sidcar/sim_state.h): the ODE constraint force read, the
// slip at the step's start and the recorded state.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  ClutchElement *e = data;
  for (int i = 0; i < s->model->nclutch; ++i) {
    SC_STATE_PUT(w, e[i].ode.fb);
    SC_STATE_PUT(w, e[i].ode.slip_begin);
    SC_STATE_PUT(w, e[i].ode.state);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  ClutchElement *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->nclutch; ++i)
    ok = ok && SC_STATE_GET(r, e[i].ode.fb) &&
         SC_STATE_GET(r, e[i].ode.slip_begin) &&
         SC_STATE_GET(r, e[i].ode.state);
  return ok;
}

const scSimKind sc_kind_clutch = {.name = "clutch", .build = build,
                                  .after = after, .settled = refresh,
                                  .restart = refresh, .destroy = scs_kind_free,
    .save = save_state, .load = load_state};

bool scs_clutch_engaged(const scSim *s, int i) {
  const ClutchElement *e = sc_sim_kind_data(s, &sc_kind_clutch);
  if (!e || i < 0 || i >= s->model->nclutch) return false;
  return capacity(&e[i]) > 0.0;
}

scOdeClutch *scs_clutch_ode(scSim *s, int i) {
  ClutchElement *e = sc_sim_kind_data(s, &sc_kind_clutch);
  return e && i >= 0 && i < s->model->nclutch ? &e[i].ode : NULL;
}

int sc_sim_clutch_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nclutch; ++i)
    if (strcmp(s->model->clutch[i].name, name) == 0) return i;
  return -1;
}

const scClutchState *sc_sim_clutch_state(const scSim *s, int i) {
  const ClutchElement *e = sc_sim_kind_data(s, &sc_kind_clutch);
  if (!e || i < 0 || i >= s->model->nclutch) return NULL;
  return &e[i].ode.state;
}
