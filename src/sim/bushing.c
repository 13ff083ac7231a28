// sidcar:bushing at run time: the 6-DOF SID bushing (sidcar/ode_sid.h)
// between the bodies of link1 and link2.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

// The mass [kg] (translation) or moment [kg m^2] (rotation, bounded above
// by the trace of the inertia) a channel's force acts on: the two bodies'
// reduced value, the moving body's alone against the world.
static double channel_mass(dBodyID b1, dBodyID b2, bool rotation) {
  double v[2] = {HUGE_VAL, HUGE_VAL};
  dBodyID b[2] = {b1, b2};
  for (int i = 0; i < 2; ++i) {
    if (!b[i] || dBodyIsKinematic(b[i])) continue;
    dMass mass;
    dBodyGetMass(b[i], &mass);
    v[i] = rotation ? mass.I[0] + mass.I[5] + mass.I[10] : mass.mass;
  }
  if (isinf(v[0])) return v[1];
  if (isinf(v[1])) return v[0];
  return v[0] * v[1] / (v[0] + v[1]);
}

// Explicit stiffness: a channel of stiffness k (the backbone's slope at
// x = 0) on mass m oscillates unbounded once k dt^2 / m >= 4 (omega dt >= 2
// for ODE's semi-implicit Euler), whatever the constraints add.
static bool check_stability(const scSim *s, const scBushing *bu, dBodyID b1,
                            dBodyID b2, scError *err) {
  static const char *names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  double dt = s->opt.dt;
  for (int c = 0; c < 6; ++c) {
    double k = 0.0;
    sc_curve_eval(&bu->channel[c].curve, 0.0, &k);
    double mass = channel_mass(b1, b2, c >= 3);
    if (!(k > 0.0) || !(mass > 0.0) || isinf(mass)) continue;
    double r = k * dt * dt / mass;
    if (r < 4.0) continue;
    sc_error_set(err, "%s:%d: bushing '%s' channel %s: stiffness %g %s with "
                      "dt = %g s on %g %s gives k dt^2 / m = %.3g >= 4: the "
                      "explicit spring is unstable; take dt < %.3g s",
                 s->model->path, bu->line, bu->name, names[c], k,
                 c >= 3 ? "N*m/rad" : "N/m", dt, mass,
                 c >= 3 ? "kg m^2" : "kg", r, 2.0 * sqrt(mass / k));
    return false;
  }
  return true;
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  scOdeBushing *e = scs_kind_array(data, m->nbushing, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->nbushing; ++i) {
    const scBushing *bu = &m->bushing[i];
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = sc_sim_link_body(s, bu->link1);
    def.body2 = sc_sim_link_body(s, bu->link2);
    if (def.body1 == def.body2) {
      sc_error_set(err, "%s:%d: bushing '%s' joins links of one rigid body",
                   m->path, bu->line, bu->name);
      return false;
    }
    if (!def.body2) { // keep the moving body second
      sc_error_set(err, "%s:%d: bushing '%s': link2 '%s' is fixed to the "
                        "world; put the moving link second", m->path,
                   bu->line, bu->name, m->link[bu->link2].name);
      return false;
    }
    // Frame 1 in body1's frame, or in the world for a fixed link1.
    scPose f1 = bu->frame1;
    if (bu->link1 >= 0) {
      scPose base = def.body1 ? s->link_in_body[bu->link1]
                              : s->link_zero[bu->link1];
      f1 = sc_pose_mul(&base, &bu->frame1);
    }
    scPose f2 = sc_pose_mul(&s->link_in_body[bu->link2], &bu->frame2);
    memcpy(def.pos1, f1.p, sizeof def.pos1);
    memcpy(def.quat1, f1.q, sizeof def.quat1);
    memcpy(def.pos2, f2.p, sizeof def.pos2);
    memcpy(def.quat2, f2.q, sizeof def.quat2);
    for (int c = 0; c < 6; ++c) def.channel[c] = &bu->channel[c];
    if (!check_stability(s, bu, def.body1, def.body2, err)) return false;
    if (!sc_ode_bushing_init(&e[i], &def, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: bushing '%s'", m->path, bu->line,
               bu->name);
      sc_error_prefix(err, where);
      return false;
    }
    if (!scs_registered(sc_force_registry_add_bushing(s->forces, bu->name,
                                                      &e[i]), err))
      return false;
  }
  return true;
}

// The equilibrium search relaxes the channels (sc_sid_relax_step).
static void settle(scSim *s, void *data, bool begin) {
  scOdeBushing *e = data;
  for (int i = 0; i < s->model->nbushing; ++i) e[i].relaxing = begin;
}

// SID states at the static deflection; the channels show the static
// values (a zero-length look at the state).
static void settled(scSim *s, void *data) {
  scOdeBushing *e = data;
  for (int i = 0; i < s->model->nbushing; ++i) {
    sc_ode_bushing_settle(&e[i]);
    double x[6], v[6];
    sc_ode_bushing_deflection(&e[i], x, v);
    for (int c = 0; c < 6; ++c) {
      scChannel *ch = &e[i].channel[c];
      ch->x = x[c];
      ch->v = 0.0;
      ch->spring = sc_curve_force(&e[i].def.channel[c]->curve, x[c]);
      ch->damping = 0.0;
      ch->total = ch->spring;
    }
  }
}

// The run state (sidcar/sim_state.h): SID states, the last channel values,
// forces and the damping cap's bounds.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  scOdeBushing *e = data;
  for (int i = 0; i < s->model->nbushing; ++i) {
    for (int c = 0; c < 6; ++c) sc_state_put_sid(w, &e[i].state[c]);
    SC_STATE_PUT(w, e[i].channel);
    SC_STATE_PUT(w, e[i].force_world);
    SC_STATE_PUT(w, e[i].torque_world);
    SC_STATE_PUT(w, e[i].mobility);
    SC_STATE_PUT(w, e[i].point_world);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  scOdeBushing *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->nbushing; ++i) {
    for (int c = 0; c < 6; ++c)
      ok = ok && sc_state_get_sid(r, &e[i].state[c]);
    ok = ok && SC_STATE_GET(r, e[i].channel) &&
         SC_STATE_GET(r, e[i].force_world) &&
         SC_STATE_GET(r, e[i].torque_world) &&
         SC_STATE_GET(r, e[i].mobility) && SC_STATE_GET(r, e[i].point_world);
  }
  return ok;
}

const scSimKind sc_kind_bushing = {.name = "bushing", .build = build,
                                   .settle = settle, .settled = settled, .destroy = scs_kind_free,
    .save = save_state, .load = load_state};

const scOdeBushing *sc_sim_bushing(const scSim *s, int i) {
  const scOdeBushing *e = sc_sim_kind_data(s, &sc_kind_bushing);
  return (e && i >= 0 && i < s->model->nbushing) ? &e[i] : NULL;
}
