// Exact slider-crank kinematics and their crank-angle derivatives
// (sidcar/slider_crank.h). The crank pin turns about the axis:
//   p(theta) = O + Rot(a, theta) (p0 - O),  p' = a x (p - O),  p'' = a x p'.
// The piston pin q = c + u t lies on the bore line through c = q0 with
// direction u at rod length l from p: with d = p - c and D = d - u (u.d)
// (its part normal to the bore), S = sqrt(l^2 - |D|^2),
//   t   = u.d + S
//   t'  = u.p' - D.p' / S
//   t'' = u.p'' - (|p'_n|^2 + D.p'') / S - (D.p')^2 / S^3,
// p'_n = p' - u (u.p'). The rod's unit direction e = (q - p) / l turns
// about a (the mechanism is planar) by beta: beta' = a.(e x e'),
// beta'' = a.(e x e''); its COM p + Rot(a, beta) k0, k0 = rod_com0 - p0.
#include <math.h>

#include "sidcar/slider_crank.h"
#include "sidcar/vec3.h"

void sc_slider_crank_rotate(const double axis[3], double angle,
                            const double v[3], double out[3]) {
  double c = cos(angle), s = sin(angle), axv[3];
  sc_vec3_cross(axis, v, axv);
  double av = sc_vec3_dot(axis, v);
  for (int i = 0; i < 3; ++i)
    out[i] = v[i] * c + axv[i] * s + axis[i] * av * (1.0 - c);
}

bool sc_slider_crank_init(scSliderCrank *g, const char **why) {
  if (!sc_vec3_unit(g->axis)) {
    *why = "the crank axis is zero";
    return false;
  }
  if (!sc_vec3_unit(g->bore)) {
    *why = "the bore direction is zero";
    return false;
  }
  if (fabs(sc_vec3_dot(g->axis, g->bore)) > 1e-6) {
    *why = "the bore is not normal to the crank axis";
    return false;
  }
  double r[3], l[3];
  for (int i = 0; i < 3; ++i) {
    r[i] = g->pin0[i] - g->axis_point[i];
    l[i] = g->gudgeon0[i] - g->pin0[i];
  }
  double ra = sc_vec3_dot(r, g->axis);
  for (int i = 0; i < 3; ++i) r[i] -= ra * g->axis[i];
  if (!(sqrt(sc_vec3_dot(r, r)) > 1e-9)) {
    *why = "the crank pin is on the crank axis";
    return false;
  }
  g->rod_length = sqrt(sc_vec3_dot(l, l));
  if (!(g->rod_length > sqrt(sc_vec3_dot(r, r)))) {
    *why = "the con-rod is not longer than the crank radius";
    return false;
  }
  return true;
}

void sc_slider_crank_eval(const scSliderCrank *g, double theta,
                          scSliderCrankPose *o) {
  const double *a = g->axis, *u = g->bore, *c = g->gudgeon0;
  double l = g->rod_length;
  double r0[3], rr[3], p[3], p1[3], p2[3];
  for (int i = 0; i < 3; ++i) r0[i] = g->pin0[i] - g->axis_point[i];
  sc_slider_crank_rotate(a, theta, r0, rr);
  for (int i = 0; i < 3; ++i) p[i] = g->axis_point[i] + rr[i];
  sc_vec3_cross(a, rr, p1);
  sc_vec3_cross(a, p1, p2);
  double d[3], D[3], p1n[3];
  for (int i = 0; i < 3; ++i) d[i] = p[i] - c[i];
  double ud = sc_vec3_dot(u, d), up1 = sc_vec3_dot(u, p1);
  for (int i = 0; i < 3; ++i) {
    D[i] = d[i] - u[i] * ud;
    p1n[i] = p1[i] - u[i] * up1;
  }
  double S = sqrt(fmax(l * l - sc_vec3_dot(D, D), 0.0));
  double Dp1 = sc_vec3_dot(D, p1);
  double t = ud + S;
  double t1 = up1 - Dp1 / S;
  double t2 = sc_vec3_dot(u, p2) -
              (sc_vec3_dot(p1n, p1n) + sc_vec3_dot(D, p2)) / S -
              Dp1 * Dp1 / (S * S * S);
  // t at theta 0 (the geometry's own closure) is the travel's origin
  double d0[3];
  for (int i = 0; i < 3; ++i) d0[i] = g->pin0[i] - c[i];
  double ud0 = sc_vec3_dot(u, d0), dd0 = sc_vec3_dot(d0, d0);
  double t0 = ud0 + sqrt(fmax(l * l - (dd0 - ud0 * ud0), 0.0));
  o->slide = t - t0;
  o->slide_d = t1;
  double q[3], q1[3], q2[3];
  for (int i = 0; i < 3; ++i) {
    q[i] = c[i] + u[i] * (t - t0);
    q1[i] = u[i] * t1;
    q2[i] = u[i] * t2;
    o->piston[i] = g->piston_com0[i] + u[i] * (t - t0);
    o->piston_d[i] = q1[i];
    o->piston_dd[i] = q2[i];
  }
  double e[3], e1[3], e2[3], e0[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = (q[i] - p[i]) / l;
    e1[i] = (q1[i] - p1[i]) / l;
    e2[i] = (q2[i] - p2[i]) / l;
    e0[i] = (g->gudgeon0[i] - g->pin0[i]) / l;
  }
  double x[3];
  sc_vec3_cross(e0, e, x);
  o->beta = atan2(sc_vec3_dot(a, x), sc_vec3_dot(e0, e));
  sc_vec3_cross(e, e1, x);
  o->beta_d = sc_vec3_dot(a, x);
  sc_vec3_cross(e, e2, x);
  o->beta_dd = sc_vec3_dot(a, x);
  double k0[3], k[3], ak[3], aak[3];
  for (int i = 0; i < 3; ++i) k0[i] = g->rod_com0[i] - g->pin0[i];
  sc_slider_crank_rotate(a, o->beta, k0, k);
  sc_vec3_cross(a, k, ak);
  sc_vec3_cross(a, ak, aak);
  for (int i = 0; i < 3; ++i) {
    o->rod[i] = p[i] + k[i];
    o->rod_d[i] = p1[i] + o->beta_d * ak[i];
    o->rod_dd[i] = p2[i] + o->beta_dd * ak[i] + o->beta_d * o->beta_d * aak[i];
  }
}
