// Rotation math for the ODE force elements (private to src/ode and its
// tests): unit quaternions (w, x, y, z, ODE's order), 3x3 rotation matrices
// (row-major, R[3*i + j]), the rotation vector (exp and log maps) and the
// right Jacobian of SO(3) and its inverse.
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

// --- small vector helpers (header-only) -------------------------------------

static inline double sc_v3_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void sc_v3_cross(const double a[3], const double b[3],
                               double out[3]) {
  double c0 = a[1] * b[2] - a[2] * b[1];
  double c1 = a[2] * b[0] - a[0] * b[2];
  double c2 = a[0] * b[1] - a[1] * b[0];
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
}

/// out = R v
static inline void sc_m3_mul_v(const double R[9], const double v[3],
                               double out[3]) {
  double o0 = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
  double o1 = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
  double o2 = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
  out[0] = o0;
  out[1] = o1;
  out[2] = o2;
}

/// out = R^T v
static inline void sc_m3_tmul_v(const double R[9], const double v[3],
                                double out[3]) {
  double o0 = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
  double o1 = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
  double o2 = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
  out[0] = o0;
  out[1] = o1;
  out[2] = o2;
}

// --- quaternions --------------------------------------------------------------

/// out = a * b (Hamilton product; rotation b first, then a). out may alias.
void sc_quat_mul(const double a[4], const double b[4], double out[4]);

/// out = conjugate of q (the inverse rotation for a unit q). out may alias.
void sc_quat_conj(const double q[4], double out[4]);

/// |q| (Euclidean norm of the four components).
double sc_quat_norm(const double q[4]);

/// The rotation matrix of a unit quaternion.
void sc_quat_to_matrix(const double q[4], double R[9]);

/// A unit quaternion (w >= 0) of a rotation matrix (Shepperd's method: the
/// largest of w, x, y, z is found first, so it is accurate at any angle).
void sc_quat_from_matrix(const double R[9], double q[4]);

// --- exp and log maps ---------------------------------------------------------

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

// --- right Jacobian -------------------------------------------------------------

/// 1/t^2 - (1 + cos t) / (2 t sin t), the [theta]x^2 coefficient of J_r^{-1}
/// at angle t = |theta| in [0, pi] (series for small t; 1/pi^2 at pi).
double sc_rot_jr_inv_coef(double t);

/// out = J_r(theta) v.
void sc_rot_jr(const double theta[3], const double v[3], double out[3]);

/// out = J_r^{-1}(theta) v, with coef = sc_rot_jr_inv_coef(|theta|).
void sc_rot_jr_inv(const double theta[3], double coef, const double v[3],
                   double out[3]);

/// out = J_r^{-T}(theta) m = m - 1/2 theta x m + coef theta x (theta x m):
/// the torque (body frame) conjugate to generalised moments m on theta.
void sc_rot_jr_inv_transpose(const double theta[3], double coef,
                             const double m[3], double out[3]);

#endif
