/// @file pose.h
/// Rigid transforms (scPose: position + unit quaternion w, x, y, z) and the
/// quaternion math of every layer: the model, the ODE force elements and
/// the renderer (the math layer, src/math, libm only). Short ones inline;
/// src/math/pose.c has the rest.
///
/// Quaternions are (w, x, y, z), ODE's order; rotation matrices are
/// row-major 3x3, R[3 * i + j].
#ifndef SIDCAR_POSE_H
#define SIDCAR_POSE_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A rigid transform: position [m] and unit quaternion (w, x, y, z).
/// Maps child-frame coordinates to parent-frame coordinates:
/// p_parent = p + R(q) p_child.
typedef struct scPose {
  double p[3]; ///< translation [m]
  double q[4]; ///< rotation, unit quaternion w, x, y, z [-]
} scPose;

static inline scPose sc_pose_identity(void) {
  scPose p = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};
  return p;
}

/// Quaternion product a * b (Hamilton; rotation b first, then a). out may
/// alias a or b.
static inline void sc_quat_mul(const double a[4], const double b[4],
                               double out[4]) {
  double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  out[0] = w;
  out[1] = x;
  out[2] = y;
  out[3] = z;
}

/// out = conjugate of q (the inverse rotation for a unit q). out may alias.
static inline void sc_quat_conj(const double q[4], double out[4]) {
  out[0] = q[0];
  out[1] = -q[1];
  out[2] = -q[2];
  out[3] = -q[3];
}

/// |q| (Euclidean norm of the four components).
static inline double sc_quat_norm(const double q[4]) {
  return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

/// v' = R(q) v.
static inline void sc_quat_rotate(const double q[4], const double v[3],
                                  double out[3]) {
  // t = 2 (q_vec x v); v' = v + w t + q_vec x t
  double t[3] = {2.0 * (q[2] * v[2] - q[3] * v[1]),
                 2.0 * (q[3] * v[0] - q[1] * v[2]),
                 2.0 * (q[1] * v[1] - q[2] * v[0])};
  double r[3] = {v[0] + q[0] * t[0] + (q[2] * t[2] - q[3] * t[1]),
                 v[1] + q[0] * t[1] + (q[3] * t[0] - q[1] * t[2]),
                 v[2] + q[0] * t[2] + (q[1] * t[1] - q[2] * t[0])};
  out[0] = r[0];
  out[1] = r[1];
  out[2] = r[2];
}

/// The rotation matrix of a unit quaternion, row-major R[3 * i + j].
static inline void sc_quat_to_matrix(const double q[4], double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double xx = x * x, yy = y * y, zz = z * z;
  double xy = x * y, xz = x * z, yz = y * z;
  double wx = w * x, wy = w * y, wz = w * z;
  R[0] = 1.0 - 2.0 * (yy + zz);
  R[1] = 2.0 * (xy - wz);
  R[2] = 2.0 * (xz + wy);
  R[3] = 2.0 * (xy + wz);
  R[4] = 1.0 - 2.0 * (xx + zz);
  R[5] = 2.0 * (yz - wx);
  R[6] = 2.0 * (xz - wy);
  R[7] = 2.0 * (yz + wx);
  R[8] = 1.0 - 2.0 * (xx + yy);
}

/// Quaternion of a rotation by `angle` [rad] about the unit `axis`.
static inline void sc_quat_axis_angle(const double axis[3], double angle,
                                      double out[4]) {
  double s = sin(0.5 * angle);
  out[0] = cos(0.5 * angle);
  out[1] = axis[0] * s;
  out[2] = axis[1] * s;
  out[3] = axis[2] * s;
}

/// Normalises q in place; the identity if its norm is 0 or not finite.
void sc_quat_normalize(double q[4]);

/// URDF's roll-pitch-yaw [rad] (fixed axes x, then y, then z) as a unit
/// quaternion, the same as urdfdom's Rotation::setFromRPY.
void sc_quat_from_rpy(double roll, double pitch, double yaw, double q[4]);

/// A unit quaternion (w >= 0) of a rotation matrix (Shepperd's method: the
/// largest of w, x, y, z is found first, so it is accurate at any angle).
void sc_quat_from_matrix(const double R[9], double q[4]);

/// a * b: the pose of frame c in frame a, given b = c in b's parent a.
static inline scPose sc_pose_mul(const scPose *a, const scPose *b) {
  scPose r;
  sc_quat_rotate(a->q, b->p, r.p);
  r.p[0] += a->p[0];
  r.p[1] += a->p[1];
  r.p[2] += a->p[2];
  sc_quat_mul(a->q, b->q, r.q);
  double n = sc_quat_norm(r.q);
  for (int i = 0; i < 4; ++i) r.q[i] /= n;
  return r;
}

static inline scPose sc_pose_inverse(const scPose *a) {
  scPose r;
  sc_quat_conj(a->q, r.q);
  sc_quat_rotate(r.q, a->p, r.p);
  r.p[0] = -r.p[0];
  r.p[1] = -r.p[1];
  r.p[2] = -r.p[2];
  return r;
}

#ifdef __cplusplus
}
#endif

#endif
