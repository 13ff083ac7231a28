/// @file vec3.h
/// Three-vector helpers (header-only, the math layer with sidcar/pose.h):
/// one definition instead of a copy in every file. (src/ode/rotation.h
/// builds its rotation math on these; the renderer's camera its axes.)
#ifndef SIDCAR_VEC3_H
#define SIDCAR_VEC3_H

#include <math.h>
#include <stdbool.h>

static inline double sc_vec3_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// out = a x b (out may be a or b).
static inline void sc_vec3_cross(const double a[3], const double b[3],
                                 double out[3]) {
  double c0 = a[1] * b[2] - a[2] * b[1];
  double c1 = a[2] * b[0] - a[0] * b[2];
  double c2 = a[0] * b[1] - a[1] * b[0];
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
}

/// Scales a to unit length; false (a unchanged) if |a| <= 1e-12.
static inline bool sc_vec3_unit(double a[3]) {
  double n = sqrt(sc_vec3_dot(a, a));
  if (!(n > 1e-12)) return false;
  for (int i = 0; i < 3; ++i) a[i] /= n;
  return true;
}

#endif
