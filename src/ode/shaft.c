// The half-shaft (sidcar/ode_shaft.h): SID on the twist about the line
// between two CV joint centres; a pure torque, no force.
#include <math.h>
#include <string.h>

#include "damping_cap.h"
#include "rotation.h"
#include "sidcar/ode_shaft.h"

static void point_world(dBodyID b, const double p[3], double out[3]) {
  if (!b) {
    memcpy(out, p, 3 * sizeof *out);
    return;
  }
  dVector3 w;
  dBodyGetRelPointPos(b, p[0], p[1], p[2], w);
  for (int i = 0; i < 3; ++i) out[i] = w[i];
}

// Unit s and the distance |p2 - p1| [m] now.
static double shaft_axis(const scShaftDef *d, double s[3]) {
  double p1[3], p2[3];
  point_world(d->body1, d->point1, p1);
  point_world(d->body2, d->point2, p2);
  for (int i = 0; i < 3; ++i) s[i] = p2[i] - p1[i];
  double n = sqrt(sc_vec3_dot(s, s));
  for (int i = 0; n > 0.0 && i < 3; ++i) s[i] /= n;
  return n;
}

// (w2 - w1) . s
static double rate_about(const scShaftDef *d, const double s[3]) {
  const dReal *w2 = dBodyGetAngularVel(d->body2);
  double r = s[0] * w2[0] + s[1] * w2[1] + s[2] * w2[2];
  if (d->body1) {
    const dReal *w1 = dBodyGetAngularVel(d->body1);
    r -= s[0] * w1[0] + s[1] * w1[1] + s[2] * w1[2];
  }
  return r;
}

bool sc_ode_shaft_init(scOdeShaft *e, const scShaftDef *def, scError *err) {
  if (!def->body2) {
    sc_error_set(err, "shaft: body2 must not be 0 (put the world first)");
    return false;
  }
  if (def->body1 == def->body2) {
    sc_error_set(err, "shaft: body1 and body2 are the same body");
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (!isfinite(def->point1[i]) || !isfinite(def->point2[i])) {
      sc_error_set(err, "shaft: point%d[%d] is not finite",
                   isfinite(def->point1[i]) ? 2 : 1, i);
      return false;
    }
  }
  if (!def->params) {
    sc_error_set(err, "shaft: params are NULL");
    return false;
  }
  if (!sc_sid_validate(def->params, err)) {
    sc_error_prefix(err, "shaft");
    return false;
  }
  double s[3], len = shaft_axis(def, s);
  if (!(len > 1e-9)) {
    sc_error_set(err, "shaft: the joint centres coincide (%.3g m apart): "
                 "the shaft has no axis", len);
    return false;
  }
  memset(e, 0, sizeof *e);
  e->def = *def;
  e->state = sc_sid_state_zero();
  memcpy(e->axis, s, sizeof e->axis);
  e->mobility = sc_ode_turn_mobility(def->body1, s) +
                sc_ode_turn_mobility(def->body2, s);
  return true;
}

void sc_ode_shaft_rate(const scOdeShaft *e, double s[3], double *rate) {
  shaft_axis(&e->def, s);
  *rate = rate_about(&e->def, s);
}

void sc_ode_shaft_apply(scOdeShaft *e, double dt) {
  // Work of the last step's damping torque: it was constant over the step
  // about the old axis, and ODE changes each rate linearly in the step.
  double v_end_old_axis = rate_about(&e->def, e->axis);
  e->dissipated += e->channel.damping * e->dt_last * 0.5 *
                   (e->rate_last + v_end_old_axis);
  double s[3], v;
  sc_ode_shaft_rate(e, s, &v);
  double x = e->channel.x + e->dt_last * v;
  scSidForce f = sc_ode_sid_force(e->def.params, &e->state, x, v,
                                  e->mobility, dt, e->relaxing);
  e->channel = (scChannel){x, v, f.spring, f.damping, f.total, e->state.y};
  memcpy(e->axis, s, sizeof e->axis);
  e->dt_last = dt;
  e->rate_last = v;
  double t = f.total;
  if (e->def.body1) dBodyAddTorque(e->def.body1, t * s[0], t * s[1], t * s[2]);
  dBodyAddTorque(e->def.body2, -t * s[0], -t * s[1], -t * s[2]);
}

void sc_ode_shaft_restart(scOdeShaft *e) {
  e->dt_last = 0.0;
  e->channel.damping = 0.0; // no pending work
}

void sc_ode_shaft_settle(scOdeShaft *e) {
  scChannel *c = &e->channel;
  e->state = sc_sid_state_settled(e->def.params, c->x);
  sc_ode_shaft_restart(e);
  e->dissipated = 0.0;
  sc_ode_shaft_rate(e, e->axis, &e->rate_last);
  c->v = e->rate_last; // the static values, for a row before the next step
  c->spring = c->total = sc_curve_force(&e->def.params->curve, c->x);
  c->damping = 0.0;
  c->y = e->state.y;
}

static void shaft_fn(void *element, double dt) {
  sc_ode_shaft_apply(element, dt);
}

int sc_force_registry_add_shaft(scForceRegistry *r, const char *name,
                                scOdeShaft *e) {
  if (!e) return -1;
  static const char *const names[1] = {"twist"};
  static const scChannelKind kinds[1] = {SC_CHANNEL_ANGULAR};
  return sc_force_registry_add(r, name, shaft_fn, e, &e->channel, 1, names,
                               kinds);
}
