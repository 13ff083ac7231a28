// The slip-based tire law (sidcar/tire_law.h): the simplified Magic
// Formula with relaxation states; libm only.
// docs/tire.md derives the conventions and gives the measured results.
#include "sidcar/tire_law.h"

#include <math.h>
#include <string.h>

// Largest lagged slip ratio and slip angle tangent: past the peak the
// force is saturated, and a deflection that grows without bound while the
// wheel slides at standstill would take as long to unwind.
static const double kMaxKappa = 1.0, kMaxTanAlpha = 1.5;

scTireParams sc_tire_default_params(void) {
  scTireParams p;
  p.radius = 0.3;
  p.kz = 2.0e5;
  p.cz = 200.0;
  p.mu = 1.0;
  p.cx = 20.0;
  p.cy = 10.0;
  p.shape_x = 1.65;
  p.shape_y = 1.3;
  p.curv_x = 0.0;
  p.curv_y = 0.0;
  p.sigma_x = 0.3;
  p.sigma_y = 0.5;
  p.damping_x = 0.0;
  p.rolling = 0.01;
  p.v_roll = 0.1;
  return p;
}

const char *sc_tire_validate(const scTireParams *p) {
  if (!(p->radius > 0.0) || !isfinite(p->radius)) return "'radius' must be > 0";
  if (!(p->kz > 0.0) || !isfinite(p->kz)) return "'kz' must be > 0";
  if (!(p->cz >= 0.0) || !isfinite(p->cz)) return "'cz' must be >= 0";
  if (!(p->mu > 0.0) || !isfinite(p->mu)) return "'mu' must be > 0";
  if (!(p->cx > 0.0) || !isfinite(p->cx)) return "'cx' must be > 0";
  if (!(p->cy > 0.0) || !isfinite(p->cy)) return "'cy' must be > 0";
  if (!(p->shape_x > 0.0 && p->shape_x < 2.0))
    return "'shape_x' must be in (0, 2)";
  if (!(p->shape_y > 0.0 && p->shape_y < 2.0))
    return "'shape_y' must be in (0, 2)";
  if (!(p->curv_x <= 1.0) || !isfinite(p->curv_x)) return "'curv_x' must be <= 1";
  if (!(p->curv_y <= 1.0) || !isfinite(p->curv_y)) return "'curv_y' must be <= 1";
  if (!(p->sigma_x > 0.0) || !isfinite(p->sigma_x))
    return "'sigma_x' must be > 0";
  if (!(p->sigma_y > 0.0) || !isfinite(p->sigma_y))
    return "'sigma_y' must be > 0";
  if (!(p->damping_x >= 0.0) || !isfinite(p->damping_x))
    return "'damping_x' must be >= 0";
  if (!(p->rolling >= 0.0) || !isfinite(p->rolling))
    return "'rolling' must be >= 0";
  if (!(p->v_roll > 0.0) || !isfinite(p->v_roll)) return "'v_roll' must be > 0";
  return "";
}

// D sin(C atan(B s - E (B s - atan(B s)))) with B C D = stiffness.
static double magic(double s, double stiffness, double c, double e, double d) {
  if (!(d > 0.0)) return 0.0;
  double b = stiffness / (c * d);
  double bs = b * s;
  return d * sin(c * atan(bs - e * (bs - atan(bs))));
}

double sc_tire_fx(const scTireParams *p, double k, double fz) {
  return magic(k, p->cx * fz, p->shape_x, p->curv_x, p->mu * fz);
}

double sc_tire_fy(const scTireParams *p, double a, double fz) {
  return magic(a, p->cy * fz, p->shape_y, p->curv_y, p->mu * fz);
}

// One exact step of dq/dt = -vs - |vx| q / sigma with vs, vx held.
static double relax(double q, double vs, double vx, double sigma, double dt) {
  double lam = fabs(vx) * dt / sigma;
  double decay = exp(-lam);
  double phi = lam > 1e-12 ? -expm1(-lam) / lam : 1.0;
  return q * decay - vs * dt * phi;
}

static double clampd(double x, double lim) {
  return x > lim ? lim : (x < -lim ? -lim : x);
}

void sc_tire_step(const scTireParams *p, scTireState *st,
                  const scTireKinematics *k, double dt) {
  st->vx = k->vx;
  st->penetration = k->penetration;
  double fz = 0.0;
  if (k->penetration > 0.0) fz = p->kz * k->penetration + p->cz * k->pen_rate;
  if (!(fz > 0.0)) fz = 0.0;
  st->load = fz;
  st->kappa_kin = -k->vsx / fmax(fabs(k->vx), 0.1);
  if (fz == 0.0) {
    st->u = st->v = 0.0;
    st->kappa = st->alpha = st->fx = st->fy = 0.0;
    return;
  }
  double u0 = st->u;
  st->u = clampd(relax(st->u, k->vsx, k->vx, p->sigma_x, dt),
                 kMaxKappa * p->sigma_x);
  st->v = clampd(relax(st->v, k->vsy, k->vx, p->sigma_y, dt),
                 kMaxTanAlpha * p->sigma_y);
  st->kappa = st->u / p->sigma_x;
  st->alpha = atan(st->v / p->sigma_y);
  double fx = sc_tire_fx(p, st->kappa, fz) + p->damping_x * (st->u - u0) / dt;
  double fy = sc_tire_fy(p, st->alpha, fz);
  // Combined slip: the resultant stays inside the friction circle.
  double f = hypot(fx, fy), lim = p->mu * fz;
  if (f > lim) {
    fx *= lim / f;
    fy *= lim / f;
  }
  st->fx = fx;
  st->fy = fy;
}

