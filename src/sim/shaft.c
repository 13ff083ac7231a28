// sidcar:shaft at run time: the ODE half-shaft (sidcar/ode_shaft.h) between
// the bodies of link1 and link2, the joint centres put in the body frames.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

// A point given in link l's frame, in its body's frame (in the world's for
// a link fixed to the world, or l = -1).
static void point_in_body(const scSim *s, int l, const double p[3],
                          double out[3]) {
  scPose f = sc_pose_identity();
  memcpy(f.p, p, sizeof f.p);
  if (l >= 0) {
    scPose base = sc_sim_link_body(s, l) ? s->link_in_body[l] : s->link_zero[l];
    f = sc_pose_mul(&base, &f);
  }
  memcpy(out, f.p, sizeof f.p);
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  scOdeShaft *e = scs_kind_array(data, m->nshaft, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->nshaft; ++i) {
    const scShaft *d = &m->shaft[i];
    scShaftDef def;
    memset(&def, 0, sizeof def);
    def.body1 = sc_sim_link_body(s, d->link1);
    def.body2 = sc_sim_link_body(s, d->link2);
    if (!def.body2 && def.body1) { // keep the moving body second
      sc_error_set(err, "%s:%d: shaft '%s': link2 '%s' is fixed to the "
                   "world; put the moving link second", m->path, d->line,
                   d->name, m->link[d->link2].name);
      return false;
    }
    point_in_body(s, d->link1, d->point1, def.point1);
    point_in_body(s, d->link2, d->point2, def.point2);
    def.params = &d->params;
    if (!sc_ode_shaft_init(&e[i], &def, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:shaft '%s'", m->path,
               d->line, d->name);
      sc_error_prefix(err, where);
      return false;
    }
    char name[128];
    snprintf(name, sizeof name, "%.80s.torque[N*m]", d->name);
    if (!scs_registered(sc_force_registry_add_shaft(s->forces, d->name,
                                                    &e[i]), err) ||
        !sc_sim_add_probe(s, name, &e[i].channel.total, err))
      return false;
    snprintf(name, sizeof name, "%.80s.dissipated[J]", d->name);
    if (!sc_sim_add_probe(s, name, &e[i].dissipated, err)) return false;
  }
  return true;
}

// The equilibrium search relaxes the shafts (sc_sid_relax_step).
static void settle(scSim *s, void *data, bool begin) {
  scOdeShaft *e = data;
  for (int i = 0; i < s->model->nshaft; ++i) e[i].relaxing = begin;
}

// SID states at the static twist (velocities were zeroed).
static void settled(scSim *s, void *data) {
  scOdeShaft *e = data;
  for (int i = 0; i < s->model->nshaft; ++i) sc_ode_shaft_settle(&e[i]);
}

// Velocities were set: forget the last step.
static void restart(scSim *s, void *data) {
  scOdeShaft *e = data;
  for (int i = 0; i < s->model->nshaft; ++i) sc_ode_shaft_restart(&e[i]);
}

// The run state (sidcar/sim_state.h): the SID state, the last channel
// values, axis, work, and the last step's rate and dt.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  scOdeShaft *e = data;
  for (int i = 0; i < s->model->nshaft; ++i) {
    sc_state_put_sid(w, &e[i].state);
    SC_STATE_PUT(w, e[i].channel);
    SC_STATE_PUT(w, e[i].axis);
    SC_STATE_PUT(w, e[i].dissipated);
    SC_STATE_PUT(w, e[i].dt_last);
    SC_STATE_PUT(w, e[i].rate_last);
    SC_STATE_PUT(w, e[i].mobility);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  scOdeShaft *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->nshaft; ++i)
    ok = ok && sc_state_get_sid(r, &e[i].state) && SC_STATE_GET(r, e[i].channel) &&
         SC_STATE_GET(r, e[i].axis) && SC_STATE_GET(r, e[i].dissipated) &&
         SC_STATE_GET(r, e[i].dt_last) && SC_STATE_GET(r, e[i].rate_last) &&
         SC_STATE_GET(r, e[i].mobility);
  return ok;
}

static bool shaft_moves(const scOdeShaft *e) {
  dBodyID b1 = e->def.body1, b2 = e->def.body2;
  return (b1 && !dBodyIsKinematic(b1)) || (b2 && !dBodyIsKinematic(b2));
}

// The linearisation's coordinate (sidcar/sim_linear.h): the twist the next
// apply will use, channel.x plus the last step's dt times the rate now
// (the twist is integrated from the rates: no pose gives it). A shaft
// between bodies that do not move has none.
static int coords(const scSim *s, void *data, double *x) {
  const scOdeShaft *e = data;
  int n = 0;
  for (int i = 0; i < s->model->nshaft; ++i) {
    if (!shaft_moves(&e[i])) continue;
    if (x) {
      double axis[3], v;
      sc_ode_shaft_rate(&e[i], axis, &v);
      x[n] = e[i].channel.x + e[i].dt_last * v;
    }
    n++;
  }
  return n;
}

static void set_coords(scSim *s, void *data, const double *x) {
  scOdeShaft *e = data;
  int n = 0;
  for (int i = 0; i < s->model->nshaft; ++i) {
    if (!shaft_moves(&e[i])) continue;
    double axis[3], v;
    sc_ode_shaft_rate(&e[i], axis, &v);
    e[i].channel.x = x[n++] - e[i].dt_last * v;
  }
}

const scSimKind sc_kind_shaft = {.name = "shaft", .build = build,
                                 .settle = settle, .settled = settled, .restart = restart,
                                 .destroy = scs_kind_free,
    .save = save_state, .load = load_state,
    .coords = coords, .set_coords = set_coords};

const scOdeShaft *sc_sim_shaft(const scSim *s, int i) {
  const scOdeShaft *e = sc_sim_kind_data(s, &sc_kind_shaft);
  return (e && i >= 0 && i < s->model->nshaft) ? &e[i] : NULL;
}

int sc_sim_shaft_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nshaft; ++i)
    if (strcmp(s->model->shaft[i].name, name) == 0) return i;
  return -1;
}
