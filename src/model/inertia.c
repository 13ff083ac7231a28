// The principal moments of an inertia (see inertia.h).
#include "inertia.h"

#include <math.h>

void sc_sym3_eigenvalues(const double a[6], double ev[3]) {
  // the trigonometric solution of the characteristic cubic, on the matrix
  // scaled to its largest entry (no overflow in the squares)
  double s = 0.0;
  for (int i = 0; i < 6; ++i)
    if (fabs(a[i]) > s) s = fabs(a[i]);
  if (!(s > 0.0) || !isfinite(s)) {
    ev[0] = ev[1] = ev[2] = s > 0.0 ? NAN : 0.0;
    return;
  }
  double xx = a[0] / s, xy = a[1] / s, xz = a[2] / s, yy = a[3] / s,
         yz = a[4] / s, zz = a[5] / s;
  double p1 = xy * xy + xz * xz + yz * yz;
  if (p1 == 0.0) {
    ev[0] = xx;
    ev[1] = yy;
    ev[2] = zz;
  } else {
    double q = (xx + yy + zz) / 3.0;
    double p2 = (xx - q) * (xx - q) + (yy - q) * (yy - q) +
                (zz - q) * (zz - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0);
    double b[6] = {(xx - q) / p, xy / p, xz / p, (yy - q) / p, yz / p,
                   (zz - q) / p};
    double det = b[0] * (b[3] * b[5] - b[4] * b[4]) -
                 b[1] * (b[1] * b[5] - b[4] * b[2]) +
                 b[2] * (b[1] * b[4] - b[3] * b[2]);
    double r = det / 2.0;
    if (r < -1.0) r = -1.0;
    if (r > 1.0) r = 1.0;
    double phi = acos(r) / 3.0;
    ev[2] = q + 2.0 * p * cos(phi);
    ev[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
    ev[1] = 3.0 * q - ev[0] - ev[2];
  }
  for (int i = 0; i < 3; ++i) ev[i] *= s;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (ev[j] > ev[j + 1]) {
        double t = ev[j];
        ev[j] = ev[j + 1];
        ev[j + 1] = t;
      }
}
