// The slip-based tire on ODE (sidcar/tire.h): a wheel body on a road
// plane; the law is src/sid/tire_law.c. docs/tire.md.
#include "sidcar/tire.h"

#include <math.h>
#include <string.h>

// ---------------------------------------------------------------------------
// ODE face

static double dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *o) {
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}

static bool unit3(double *a) {
  double n = sqrt(dot3(a, a));
  if (!(n > 1e-12)) return false;
  for (int i = 0; i < 3; ++i) a[i] /= n;
  return true;
}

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
  if (!unit3(t->axle_body) || !unit3(t->normal)) {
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
  double na = dot3(n, a);
  double e[3] = {n[0] - na * a[0], n[1] - na * a[1], n[2] - na * a[2]};
  scTireKinematics k = {0, 0, 0, 0, 0};
  double l[3] = {0, 0, 0}, lat[3] = {0, 0, 0};
  double rho = p->radius;
  bool upright = unit3(e);
  double ne = upright ? dot3(n, e) : 0.0;
  if (upright && ne > 1e-6) {
    double h = dot3(n, c) - t->offset;
    k.penetration = p->radius * ne - h;
    k.pen_rate = -dot3(n, vc);
    rho = h / ne;
    for (int i = 0; i < 3; ++i) t->contact[i] = c[i] - rho * e[i];
    cross3(a, n, l);
    unit3(l);
    cross3(n, l, lat);
    dVector3 vp;
    dBodyGetPointVel(t->wheel, t->contact[0], t->contact[1], t->contact[2],
                     vp);
    double vpd[3] = {vp[0], vp[1], vp[2]};
    k.vx = dot3(l, vc);
    k.vsx = dot3(l, vpd);
    k.vsy = dot3(lat, vpd);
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
  double spin = dot3(wd, a);
  t->rolling_torque = -p->rolling * st->load * rho * tanh(spin * rho / p->v_roll);
  dBodyAddTorque(t->wheel, t->rolling_torque * a[0], t->rolling_torque * a[1],
                 t->rolling_torque * a[2]);
}
