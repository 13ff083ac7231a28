/// @file pose.h
/// Rigid transforms (scPose: position + unit quaternion w, x, y, z) and the
/// few vector operations the layers share. Header-only, inline.
#ifndef SIDCAR_POSE_H
#define SIDCAR_POSE_H

#include <math.h>

#include "sidcar/model.h"

#ifdef __cplusplus
extern "C" {
#endif

static inline scPose sc_pose_identity(void) {
  scPose p = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};
  return p;
}

/// Quaternion product a * b (rotation b first, then a).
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

/// a * b: the pose of frame c in frame a, given b = c in b's parent a.
static inline scPose sc_pose_mul(const scPose *a, const scPose *b) {
  scPose r;
  sc_quat_rotate(a->q, b->p, r.p);
  r.p[0] += a->p[0];
  r.p[1] += a->p[1];
  r.p[2] += a->p[2];
  sc_quat_mul(a->q, b->q, r.q);
  double n = sqrt(r.q[0] * r.q[0] + r.q[1] * r.q[1] + r.q[2] * r.q[2] +
                  r.q[3] * r.q[3]);
  for (int i = 0; i < 4; ++i) r.q[i] /= n;
  return r;
}

static inline scPose sc_pose_inverse(const scPose *a) {
  scPose r;
  r.q[0] = a->q[0];
  r.q[1] = -a->q[1];
  r.q[2] = -a->q[2];
  r.q[3] = -a->q[3];
  sc_quat_rotate(r.q, a->p, r.p);
  r.p[0] = -r.p[0];
  r.p[1] = -r.p[1];
  r.p[2] = -r.p[2];
  return r;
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

#ifdef __cplusplus
}
#endif

#endif
