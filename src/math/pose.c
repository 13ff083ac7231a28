// Quaternions: normalising, from URDF's roll-pitch-yaw, from a rotation
// matrix (see sidcar/pose.h).
#include "sidcar/pose.h"

#include <math.h>

void sc_quat_normalize(double q[4]) {
  double n = sc_quat_norm(q);
  if (!(n > 0.0) || !isfinite(n)) {
    q[0] = 1.0;
    q[1] = q[2] = q[3] = 0.0;
    return;
  }
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

void sc_quat_from_rpy(double roll, double pitch, double yaw, double q[4]) {
  double phi = roll / 2.0, the = pitch / 2.0, psi = yaw / 2.0;
  double cr = cos(phi), sr = sin(phi), cp = cos(the), sp = sin(the);
  double cy = cos(psi), sy = sin(psi);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
  sc_quat_normalize(q);
}

void sc_quat_from_matrix(const double R[9], double q[4]) {
  double tr = R[0] + R[4] + R[8];
  // 4 w^2 - 1 = tr, 4 x^2 - 1 = R00 - R11 - R22 + ..., pick the largest.
  double cand[4] = {tr, R[0] - R[4] - R[8], R[4] - R[0] - R[8],
                    R[8] - R[0] - R[4]};
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (cand[i] > cand[best]) best = i;
  double s = 2.0 * sqrt(1.0 + cand[best]); // 4 |component|
  double w, x, y, z;
  switch (best) {
  case 0:
    w = 0.25 * s;
    x = (R[7] - R[5]) / s;
    y = (R[2] - R[6]) / s;
    z = (R[3] - R[1]) / s;
    break;
  case 1:
    x = 0.25 * s;
    w = (R[7] - R[5]) / s;
    y = (R[1] + R[3]) / s;
    z = (R[2] + R[6]) / s;
    break;
  case 2:
    y = 0.25 * s;
    w = (R[2] - R[6]) / s;
    x = (R[1] + R[3]) / s;
    z = (R[5] + R[7]) / s;
    break;
  default:
    z = 0.25 * s;
    w = (R[3] - R[1]) / s;
    x = (R[2] + R[6]) / s;
    y = (R[5] + R[7]) / s;
    break;
  }
  double sign = w < 0.0 ? -1.0 : 1.0;
  double n = sign / sqrt(w * w + x * x + y * y + z * z);
  q[0] = w * n;
  q[1] = x * n;
  q[2] = y * n;
  q[3] = z * n;
}
