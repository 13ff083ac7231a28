// sidcar:clutch at run time: the ODE face (sidcar/clutch.h) between the
// child bodies of the two hinges, with capacity = engagement x surfaces x
// mu x clamp_force x radius; the engagement (0..1, default 1) is the run's
// input clutch.<name>. docs/clutch.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

struct ClutchElement {
  const scClutch *def;
  scOdeClutch ode;
  double engagement; // [-], 0..1
  double max_capacity; // [N m], fully engaged
};

static void clutch_before(void *element, double dt) {
  (void)dt;
  ClutchElement *c = element;
  sc_ode_clutch_before_step(&c->ode, c->engagement * c->max_capacity);
}

bool scs_build_clutches(scSim *s, scError *err) {
  const scModel *m = s->model;
  if (m->nclutch == 0) return true;
  s->clutch = calloc((size_t)m->nclutch, sizeof *s->clutch);
  if (!s->clutch) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nclutch; ++i) {
    const scClutch *d = &m->clutch[i];
    ClutchElement *c = &s->clutch[i];
    c->def = d;
    c->engagement = 1.0;
    c->max_capacity = d->surfaces * d->mu * d->clamp_force * d->radius;
    const scJoint *j1 = &m->joint[d->joint1], *j2 = &m->joint[d->joint2];
    dBodyID b1 = scs_link_body(s, j1->child), b2 = scs_link_body(s, j2->child);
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
    sc_force_registry_add(s->forces, d->name, clutch_before, c, NULL, 0, NULL,
                          NULL);
    const scClutchState *st = &c->ode.state;
    static const char *const what[] = {
        "slip[rad/s]", "torque[N*m]", "locked[-]", "capacity[N*m]",
        "dissipated[J]"};
    const double *src[] = {&st->slip, &st->torque, &st->locked,
                           &st->capacity, &st->dissipated};
    if (!scs_add_probes(s, d->name, what, src, 5, err)) return false;
  }
  return true;
}

void scs_clutches_after_step(scSim *s) {
  for (int i = 0; s->clutch && i < s->model->nclutch; ++i)
    sc_ode_clutch_after_step(&s->clutch[i].ode, s->opt.dt);
}

void scs_clutches_refresh(scSim *s) {
  for (int i = 0; s->clutch && i < s->model->nclutch; ++i) {
    scOdeClutch *c = &s->clutch[i].ode;
    c->state.dissipated = 0.0;
    sc_ode_clutch_rates(c, &c->state.w1, &c->state.w2);
    c->state.slip = c->state.w1 - c->state.w2;
    c->state.locked = fabs(c->state.slip) <= c->lock_speed ? 1.0 : 0.0;
  }
}

bool scs_clutch_engaged(const scSim *s, int i) {
  if (!s->clutch || i < 0 || i >= s->model->nclutch) return false;
  return s->clutch[i].engagement * s->clutch[i].max_capacity > 0.0;
}

void scs_free_clutches(scSim *s) {
  free(s->clutch);
  s->clutch = NULL;
}

void sc_sim_set_clutch(scSim *s, int i, double engagement) {
  if (!s->clutch || i < 0 || i >= s->model->nclutch) return;
  if (!(engagement >= 0.0)) engagement = 0.0; // NaN too
  if (engagement > 1.0) engagement = 1.0;
  s->clutch[i].engagement = engagement;
}

int sc_sim_clutch_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nclutch; ++i)
    if (strcmp(s->model->clutch[i].name, name) == 0) return i;
  return -1;
}

const scClutchState *sc_sim_clutch_state(const scSim *s, int i) {
  if (!s->clutch || i < 0 || i >= s->model->nclutch) return NULL;
  return &s->clutch[i].ode.state;
}
