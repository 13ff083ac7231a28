// Quaternions, rotation vectors and the right Jacobian of SO(3). See
// rotation.h for the conventions.
#include "rotation.h"

#include <math.h>
#include <stddef.h>

// Below this angle [rad] the J_r^{-1} coefficient is its Taylor series
// 1/12 + t^2/720 + t^4/30240 (the next term, t^6/1209600, is below 1e-17
// of it there; the closed form would lose ~1e-11 to cancellation).
static const double kSeriesAngle = 1e-2;

void sc_rot_exp_quat(const double theta[3], double q[4]) {
  double t = sqrt(sc_vec3_dot(theta, theta));
  double h = 0.5 * t;
  // sin(t/2)/t, series below 1e-4 rad (error < 1e-19)
  double k = t < 1e-4 ? 0.5 - t * t / 48.0 : sin(h) / t;
  q[0] = cos(h);
  q[1] = k * theta[0];
  q[2] = k * theta[1];
  q[3] = k * theta[2];
}

void sc_rot_exp_matrix(const double theta[3], double R[9]) {
  double q[4];
  sc_rot_exp_quat(theta, q);
  sc_quat_to_matrix(q, R);
}

double sc_rot_jr_inv_coef(double t) {
  if (t < kSeriesAngle) {
    double t2 = t * t;
    return 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 / 30240.0);
  }
  // (1 + cos t) / sin t = cot(t/2): finite (0) at t = pi.
  double h = 0.5 * t;
  return 1.0 / (t * t) - cos(h) / (2.0 * t * sin(h));
}

void sc_rot_log_quat(const double q[4], double theta[3], double *jr_coef) {
  // q and -q are the same rotation; w >= 0 gives the angle in [0, pi].
  double sign = q[0] < 0.0 ? -1.0 : 1.0;
  double w = sign * q[0];
  double vx = sign * q[1], vy = sign * q[2], vz = sign * q[3];
  double s = sqrt(vx * vx + vy * vy + vz * vz); // |q| sin(t/2)
  double t, k;                                  // the angle and t / s
  if (s < 0.05 * w) {
    // u = tan(t/2) < 0.05: atan(u) / u by its series (the first term left
    // out, u^12 / 13, is below 2e-17), which spares the atan2 for the small
    // rotations of rubber elements
    double u = s / w, u2 = u * u;
    double r = 1.0 / 9.0 - u2 / 11.0; // Horner, from the last term
    r = 1.0 / 7.0 - u2 * r;
    r = 1.0 / 5.0 - u2 * r;
    r = 1.0 / 3.0 - u2 * r;
    r = 1.0 - u2 * r;
    k = 2.0 * r / w;
    t = k * s;
  } else {
    t = 2.0 * atan2(s, w); // well conditioned up to pi (w -> 0)
    k = t / s;
  }
  theta[0] = k * vx;
  theta[1] = k * vy;
  theta[2] = k * vz;
  if (jr_coef) {
    if (t < kSeriesAngle) {
      *jr_coef = sc_rot_jr_inv_coef(t);
    } else {
      // cos(t/2) / sin(t/2) = w / s whatever |q| is.
      *jr_coef = 1.0 / (t * t) - w / (2.0 * t * s);
    }
  }
}

void sc_rot_log_matrix(const double R[9], double theta[3]) {
  double q[4];
  sc_quat_from_matrix(R, q);
  sc_rot_log_quat(q, theta, NULL);
}

void sc_rot_jr(const double theta[3], const double v[3], double out[3]) {
  double t2 = sc_vec3_dot(theta, theta), t = sqrt(t2);
  double a, b;    // (1 - cos t)/t^2, (t - sin t)/t^3
  if (t < 1e-2) { // series: next terms below 1e-16 of a and b
    a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    a = (1.0 - cos(t)) / t2;
    b = (t - sin(t)) / (t2 * t);
  }
  double c1[3], c2[3];
  sc_vec3_cross(theta, v, c1);
  sc_vec3_cross(theta, c1, c2);
  for (int i = 0; i < 3; ++i) out[i] = v[i] - a * c1[i] + b * c2[i];
}
