// The slip-based tire on ODE (sidcar/tire.h): a wheel body on a road
// plane; the law is src/tire/tire_law.c. docs/tire.md.
#include "sidcar/tire.h"

#include <math.h>
#include <string.h>

#include "sidcar/vec3.h"

// ---------------------------------------------------------------------------
// ODE face

bool sc_ode_tire_init(scOdeTire *t, dBodyID wheel, const double axle_body[3],
                      const double normal[3], double offset,
                      const scTireParams *p, const char **why) {
  memset(t, 0, sizeof *t);
  const char *bad = p ? sc_tire_validate(p) : "no parameters";
  if (*bad) {
    if (why) *why = bad;
    return false;
  }
  if (!wheel) {
    if (why) *why = "no wheel body";
    return false;
  }
  t->wheel = wheel;
  memcpy(t->axle_body, axle_body, sizeof t->axle_body);
  memcpy(t->normal, normal, sizeof t->normal);
  if (!sc_vec3_unit(t->axle_body) || !sc_vec3_unit(t->normal)) {
    if (why) *why = "axle or road normal is zero";
    return false;
  }
  t->offset = offset;
  t->params = p;
  return true;
}

void sc_ode_tire_apply(scOdeTire *t, double dt) {
  const scTireParams *p = t->params;
  const double *n = t->normal;
  dVector3 aw;
  dBodyVectorToWorld(t->wheel, t->axle_body[0], t->axle_body[1],
                     t->axle_body[2], aw);
  double a[3] = {aw[0], aw[1], aw[2]};
  const dReal *cp = dBodyGetPosition(t->wheel);
  const dReal *cv = dBodyGetLinearVel(t->wheel);
  double c[3] = {cp[0], cp[1], cp[2]}, vc[3] = {cv[0], cv[1], cv[2]};
  // e: the direction in the wheel plane closest to the road normal; the
  // wheel's lowest point is c - r e.
  double na = sc_vec3_dot(n, a);
  double e[3] = {n[0] - na * a[0], n[1] - na * a[1], n[2] - na * a[2]};
  scTireKinematics k = {0, 0, 0, 0, 0};
  double l[3] = {0, 0, 0}, lat[3] = {0, 0, 0};
  double rho = p->radius;
  bool upright = sc_vec3_unit(e);
  double ne = upright ? sc_vec3_dot(n, e) : 0.0;
  if (upright && ne > 1e-6) {
    double h = sc_vec3_dot(n, c) - t->offset;
    k.penetration = p->radius * ne - h;
    k.pen_rate = -sc_vec3_dot(n, vc);
    rho = h / ne;
    for (int i = 0; i < 3; ++i) t->contact[i] = c[i] - rho * e[i];
    sc_vec3_cross(a, n, l);
    sc_vec3_unit(l);
    sc_vec3_cross(n, l, lat);
    dVector3 vp;
    dBodyGetPointVel(t->wheel, t->contact[0], t->contact[1], t->contact[2],
                     vp);
    double vpd[3] = {vp[0], vp[1], vp[2]};
    k.vx = sc_vec3_dot(l, vc);
    k.vsx = sc_vec3_dot(l, vpd);
    k.vsy = sc_vec3_dot(lat, vpd);
  } else {
    k.penetration = -1.0; // the wheel lies flat or is upside down
  }
  sc_tire_step(p, &t->state, &k, dt);
  const scTireState *st = &t->state;
  t->rolling_torque = 0.0;
  if (st->load <= 0.0) return;
  double f[3];
  for (int i = 0; i < 3; ++i)
    f[i] = st->load * n[i] + st->fx * l[i] + st->fy * lat[i];
  dBodyAddForceAtPos(t->wheel, f[0], f[1], f[2], t->contact[0], t->contact[1],
                     t->contact[2]);
  const dReal *w = dBodyGetAngularVel(t->wheel);
  double wd[3] = {w[0], w[1], w[2]};
  double spin = sc_vec3_dot(wd, a);
  t->rolling_torque = -p->rolling * st->load * rho * tanh(spin * rho / p->v_roll);
  dBodyAddTorque(t->wheel, t->rolling_torque * a[0], t->rolling_torque * a[1],
                 t->rolling_torque * a[2]);
}
