// Rotation math for the ODE force elements (private to src/ode and its
// tests): 3x3 rotation matrices (row-major, R[3*i + j]) applied to vectors,
// the rotation vector (exp and log maps) and the right Jacobian of SO(3)
// and its inverse. Quaternions (w, x, y, z, ODE's order) and their
// matrices are sidcar/pose.h's (sc_quat_mul, sc_quat_conj, sc_quat_norm,
// sc_quat_to_matrix, sc_quat_from_matrix).
//
// Conventions. R(theta) = exp([theta]x) rotates by |theta| about
// theta/|theta|. The right Jacobian J_r relates a rate of the rotation
// vector to the body-frame angular velocity: if R = R(theta(t)), then
// R^T dR/dt = [omega_body]x with omega_body = J_r(theta) dtheta/dt, so
// dtheta/dt = J_r^{-1}(theta) omega_body. With t = |theta|:
//   J_r      = I - (1 - cos t)/t^2 [theta]x + (t - sin t)/t^3 [theta]x^2
//   J_r^{-1} = I + 1/2 [theta]x + (1/t^2 - (1 + cos t)/(2 t sin t)) [theta]x^2
// (tests/ode/ode_rotation_test.c checks both against finite differences).
#ifndef SIDCAR_ODE_ROTATION_H
#define SIDCAR_ODE_ROTATION_H

#include "sidcar/pose.h"
#include "sidcar/vec3.h"

// --- small vector helpers (header-only) -------------------------------------
// dot and cross are sidcar/vec3.h's (sc_vec3_dot, sc_vec3_cross).

/// out = R v
static inline void sc_rot_mul_v(const double R[9], const double v[3],
                                double out[3]) {
  double o0 = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
  double o1 = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
  double o2 = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
  out[0] = o0;
  out[1] = o1;
  out[2] = o2;
}

/// out = R^T v
static inline void sc_rot_tmul_v(const double R[9], const double v[3],
                                 double out[3]) {
  double o0 = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
  double o1 = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
  double o2 = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
  out[0] = o0;
  out[1] = o1;
  out[2] = o2;
}

// --- exp and log maps
// ---------------------------------------------------------

/// q = exp(theta / 2): the unit quaternion of rotation vector theta [rad].
void sc_rot_exp_quat(const double theta[3], double q[4]);

/// R = exp([theta]x) (Rodrigues).
void sc_rot_exp_matrix(const double theta[3], double R[9]);

/// The rotation vector of a unit quaternion, angle in [0, pi]:
/// theta = 2 atan2(|v|, w) v / |v| after flipping q to w >= 0. Robust at 0
/// (series) and at pi (atan2 is well conditioned there). If jr_coef is not
/// NULL it receives the [theta]x^2 coefficient of J_r^{-1}(theta).
void sc_rot_log_quat(const double q[4], double theta[3], double *jr_coef);

/// The rotation vector of a rotation matrix, through sc_quat_from_matrix.
void sc_rot_log_matrix(const double R[9], double theta[3]);

// --- right Jacobian
// -------------------------------------------------------------

/// 1/t^2 - (1 + cos t) / (2 t sin t), the [theta]x^2 coefficient of J_r^{-1}
/// at angle t = |theta| in [0, pi] (series for small t; 1/pi^2 at pi).
double sc_rot_jr_inv_coef(double t);

/// out = J_r(theta) v.
void sc_rot_jr(const double theta[3], const double v[3], double out[3]);

/// out = J_r^{-1}(theta) v, with coef = sc_rot_jr_inv_coef(|theta|).
static inline void sc_rot_jr_inv(const double theta[3], double coef,
                                 const double v[3], double out[3]) {
  double c1[3], c2[3];
  sc_vec3_cross(theta, v, c1);
  sc_vec3_cross(theta, c1, c2);
  for (int i = 0; i < 3; ++i) out[i] = v[i] + 0.5 * c1[i] + coef * c2[i];
}

/// out = J_r^{-T}(theta) m = m - 1/2 theta x m + coef theta x (theta x m):
/// the torque (body frame) conjugate to generalised moments m on theta.
static inline void sc_rot_jr_inv_transpose(const double theta[3], double coef,
                                           const double m[3], double out[3]) {
  // [theta]x^T = -[theta]x and [theta]x^2 is symmetric.
  double c1[3], c2[3];
  sc_vec3_cross(theta, m, c1);
  sc_vec3_cross(theta, c1, c2);
  for (int i = 0; i < 3; ++i) out[i] = m[i] - 0.5 * c1[i] + coef * c2[i];
}

#endif
