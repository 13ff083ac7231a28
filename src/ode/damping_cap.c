// The damping cap (damping_cap.h): mobilities of a body and the limit.
#include "damping_cap.h"

#include <math.h>

// x = I^-1 b for the body's inertia (body frame, about the centre of mass)
// and b given in the world frame; false for a singular inertia.
static int inertia_solve(dBodyID b, const double w[3], double x[3]) {
  dMass m;
  dBodyGetMass(b, &m);
  const dReal *R = dBodyGetRotation(b); // 3 x 4, row-major
  double bb[3];                          // R^T w: the body frame
  for (int i = 0; i < 3; ++i)
    bb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
  double a[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = m.I[i * 4 + j];
  double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  if (!(fabs(det) > 0.0)) return 0;
  // Cramer's rule, column by column.
  for (int c = 0; c < 3; ++c) {
    double t[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = j == c ? bb[i] : a[i][j];
    x[c] = (t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) -
            t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
            t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) / det;
  }
  return 1;
}

double sc_ode_turn_mobility(dBodyID b, const double a[3]) {
  if (!b) return 0.0;
  double x[3], ab[3];
  const dReal *R = dBodyGetRotation(b);
  if (!inertia_solve(b, a, x)) return 0.0;
  for (int i = 0; i < 3; ++i)
    ab[i] = R[0 * 4 + i] * a[0] + R[1 * 4 + i] * a[1] + R[2 * 4 + i] * a[2];
  return ab[0] * x[0] + ab[1] * x[1] + ab[2] * x[2];
}

double sc_ode_point_mobility(dBodyID b, const double p[3], const double d[3]) {
  if (!b) return 0.0;
  dMass m;
  dBodyGetMass(b, &m);
  const dReal *c = dBodyGetPosition(b);
  double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  double rxd[3] = {r[1] * d[2] - r[2] * d[1], r[2] * d[0] - r[0] * d[2],
                   r[0] * d[1] - r[1] * d[0]};
  double turn = sc_ode_turn_mobility(b, rxd); // rxd is not unit: scales
  return (m.mass > 0.0 ? 1.0 / m.mass : 0.0) + turn;
}

double sc_ode_damping_cap(const scSidParams *p, double f_d, double v,
                          double mobility, double dt) {
  if (p->scheme != SC_SID_REVERSAL && p->scheme != SC_SID_TRACKING)
    return f_d;
  return sc_ode_damping_limit(f_d, v, mobility, dt);
}

scSidForce sc_ode_sid_force(const scSidParams *p, scSidState *s, double x,
                            double v, double mobility, double dt,
                            bool relaxing) {
  scSidForce f;
  if (relaxing) {
    f = sc_sid_relax_step(p, s, x, v);
    f.damping = sc_ode_damping_limit(f.damping, v, mobility, dt);
  } else {
    f = sc_sid_step(p, s, x, v, dt);
    f.damping = sc_ode_damping_cap(p, f.damping, v, mobility, dt);
  }
  f.total = f.spring + f.damping;
  return f;
}

double sc_ode_damping_limit(double f_d, double v, double mobility, double dt) {
  if (!(mobility > 0.0) || !(dt > 0.0)) return f_d;
  double limit = fabs(v) / (mobility * dt);
  return f_d > limit ? limit : f_d < -limit ? -limit : f_d;
}
