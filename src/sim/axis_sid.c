// sidcar:sid at run time: SID on a hinge or slider axis (sidcar/ode_sid.h),
// with its zero position as the input offset.<name> (steering).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/damper.h"
#include "sim_internal.h"

typedef struct AxisSids {
  scOdeAxisSid *e;     // model nsid
  int *offset_in;   // input ids of offset.<name>
} AxisSids;

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  AxisSids *k = sc_calloc(1, sizeof *k);
  *data = k;
  if (k) k->e = sc_calloc((size_t)m->nsid, sizeof *k->e);
  if (k && k->e) k->offset_in = sc_calloc((size_t)m->nsid, sizeof(int));
  if (!k || !k->e || !k->offset_in) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nsid; ++i) {
    const scJointSid *js = &m->sid[i];
    dJointID id = s->joint_id[js->joint];
    if (!id) {
      sc_error_set(err, "%s:%d: sidcar:sid '%s': joint '%s' is not "
                        "simulated as a hinge or slider", m->path, js->line,
                   js->name, m->joint[js->joint].name);
      return false;
    }
    if (!sc_ode_axis_sid_init(&k->e[i], id, &js->params, js->offset, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:sid '%s'", m->path,
               js->line, js->name);
      sc_error_prefix(err, where);
      return false;
    }
    // Explicit stiffness, as for bushings (bushing.c): the backbone's slope
    // at zero on the joint's effective mass, k dt^2 / m >= 4 diverges.
    double kz = 0.0;
    sc_curve_eval(&js->params.curve, 0.0, &kz);
    double mass = sc_ode_joint_axis_mass(id, k->e[i].slider);
    double dt = s->opt.dt;
    if (kz > 0.0 && mass > 0.0 && isfinite(mass) && kz * dt * dt / mass >= 4.0) {
      bool sl = k->e[i].slider;
      sc_error_set(err, "%s:%d: sidcar:sid '%s': stiffness %g %s with dt = "
                        "%g s on %g %s (joint '%s''s bodies) gives k dt^2 / "
                        "m = %.3g >= 4: the explicit spring is unstable; take "
                        "dt < %.3g s", m->path, js->line, js->name, kz,
                   sl ? "N/m" : "N*m/rad", dt, mass, sl ? "kg" : "kg m^2",
                   m->joint[js->joint].name, kz * dt * dt / mass,
                   2.0 * sqrt(mass / kz));
      return false;
    }
    if (!scs_registered(sc_force_registry_add_axis_sid(s->forces, js->name,
                                                      &k->e[i]), err))
      return false;
    char in[160];
    snprintf(in, sizeof in, "offset.%.120s", js->name);
    scSimInputDef def = {.name = in, .unit = k->e[i].slider ? "m" : "rad",
                         .lo = -HUGE_VAL, .hi = HUGE_VAL, .start = js->offset};
    if ((k->offset_in[i] = sc_sim_add_input(s, &def, err)) < 0) return false;
  }
  return true;
}

static void before(scSim *s, void *data) {
  AxisSids *k = data;
  for (int i = 0; i < s->model->nsid; ++i)
    k->e[i].offset = scs_input(s, k->offset_in[i]);
}

// The equilibrium search relaxes the axes (sc_sid_relax_step).
static void settle(scSim *s, void *data, bool begin) {
  AxisSids *k = data;
  for (int i = 0; i < s->model->nsid; ++i) k->e[i].relaxing = begin;
}

static void settled(scSim *s, void *data) {
  AxisSids *k = data;
  for (int i = 0; i < s->model->nsid; ++i) sc_ode_axis_sid_settle(&k->e[i]);
}

static void destroy(scSim *s, void *data) {
  (void)s;
  AxisSids *k = data;
  if (!k) return;
  free(k->e);
  free(k->offset_in);
  free(k);
}

// The run state (sidcar/sim_state.h): SID states, the last channel values,
// the continuous joint position and the damping cap's bound.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  AxisSids *k = data;
  for (int i = 0; i < s->model->nsid; ++i) {
    const scOdeAxisSid *e = &k->e[i];
    SC_STATE_PUT(w, e->offset);
    sc_state_put_sid(w, &e->state);
    SC_STATE_PUT(w, e->channel);
    SC_STATE_PUT(w, e->raw_last);
    SC_STATE_PUT(w, e->position);
    SC_STATE_PUT(w, e->mobility);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  AxisSids *k = data;
  bool ok = true;
  for (int i = 0; i < s->model->nsid; ++i) {
    scOdeAxisSid *e = &k->e[i];
    ok = ok && SC_STATE_GET(r, e->offset) && sc_state_get_sid(r, &e->state) &&
         SC_STATE_GET(r, e->channel) && SC_STATE_GET(r, e->raw_last) &&
         SC_STATE_GET(r, e->position) && SC_STATE_GET(r, e->mobility);
  }
  return ok;
}

const scSimKind sc_kind_axis_sid = {.name = "sid", .build = build,
                                    .before = before, .settle = settle,
                                    .settled = settled,
                                    .destroy = destroy,
    .save = save_state, .load = load_state};

int sc_sim_sid_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nsid; ++i)
    if (strcmp(s->model->sid[i].name, name) == 0) return i;
  return -1;
}

const scOdeAxisSid *sc_sim_axis_sid(const scSim *s, int i) {
  AxisSids *k = sc_sim_kind_data(s, &sc_kind_axis_sid);
  return (k && i >= 0 && i < s->model->nsid) ? &k->e[i] : NULL;
}
