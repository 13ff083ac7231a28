// The loss angle against frequency of each damping law (docs/sid.md, "The
// competitor"): an imposed sine x = X sin(w t) from rest, 200 samples a
// cycle, run until steady (20 cycles, and 5 / omega_1 for the paper's
// law), then a least-squares fit f = c0 + a cos + b sin over the last 5
// cycles: storage K' = b / X, loss K'' = a / X, loss angle atan(K''/K').
// Prints a table and writes a gnuplot data file. Build and run:
//   cc -O2 -Iinclude tools/research/loss_angle_table.c build/libsidcar_sid.a \
//      build/libsidcar_base.a -lm -o /tmp/loss_angle && /tmp/loss_angle DATA
#include <math.h>
#include <stdio.h>

#include "sidcar/sid.h"

static const double kK = 1e5, kLoss = 0.2, kX = 1e-3;

static void measure(const scSidParams *p, double f_hz, double *storage,
                    double *loss) {
  const int per = 200;
  const double w = 2 * M_PI * f_hz, dt = 1.0 / (f_hz * per);
  double settle_s = p->scheme == SC_SID_EXACT ? 5.0 / p->omega1 : 0.0;
  long cycles = 20 + (long)ceil(settle_s * f_hz);
  scSidState s = sc_sid_state_zero();
  double m[3][4] = {{0}};
  for (long c = 0; c < cycles; ++c)
    for (int i = 0; i < per; ++i) {
      double t = ((double)c * per + i + 1) * dt;
      double x = kX * sin(w * t), v = kX * w * cos(w * t);
      double f = sc_sid_step(p, &s, x, v, dt).total;
      if (c < cycles - 5) continue;
      double phi[3] = {1, cos(w * t), sin(w * t)};
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) m[a][b] += phi[a] * phi[b];
        m[a][3] += phi[a] * f;
      }
    }
  for (int c = 0; c < 3; ++c)
    for (int r = c + 1; r < 3; ++r) {
      double q = m[r][c] / m[c][c];
      for (int k = c; k < 4; ++k) m[r][k] -= q * m[c][k];
    }
  double sol[3];
  for (int i = 2; i >= 0; --i) {
    double acc = m[i][3];
    for (int j = i + 1; j < 3; ++j) acc -= m[i][j] * sol[j];
    sol[i] = acc / m[i][i];
  }
  *storage = sol[2] / kX;
  *loss = sol[1] / kX;
}

int main(int argc, char **argv) {
  FILE *data = argc > 1 ? fopen(argv[1], "w") : NULL;
  enum { kLaws = 5 };
  scSidParams laws[kLaws];
  const char *names[kLaws] = {"SID paper (exact)", "SID reversal", "ladder 4",
                              "ladder 8", "SID tracking"};
  laws[0] = sc_sid_default(kK, kLoss, 2 * M_PI * 0.01);
  laws[1] = laws[0];
  laws[1].scheme = SC_SID_REVERSAL;
  for (int k = 2; k < 4; ++k) {
    laws[k] = sc_sid_default(kK, kLoss, 2 * M_PI * 0.1);
    laws[k].omega2 = 2 * M_PI * 1000;
    laws[k].scheme = SC_SID_LADDER;
    laws[k].states = k == 2 ? 4 : 8;
  }
  laws[4] = laws[0]; // omega_1: the lowest frequency tracked
  laws[4].scheme = SC_SID_TRACKING;
  printf("loss angle [deg] (storage K' / k), tg = %.2f (%.2f deg), "
         "omega_1 = omega_2 = 2 pi 0.01 Hz for SID, ladders fitted over "
         "0.1-1000 Hz, viscous c = k tg / (2 pi 10 Hz)\n", kLoss,
         atan(kLoss) * 180 / M_PI);
  printf("%8s", "f [Hz]");
  for (int k = 0; k < kLaws; ++k) printf(" | %-18s", names[k]);
  printf(" | viscous\n");
  for (double lf = -1; lf <= 3.001; lf += 0.25) {
    double f = pow(10, lf), row[kLaws + 1][2];
    for (int k = 0; k < kLaws; ++k)
      measure(&laws[k], f, &row[k][0], &row[k][1]);
    row[kLaws][0] = kK; // viscous, last
    row[kLaws][1] = kK * kLoss * f / 10.0;
    bool whole = fabs(lf - round(lf)) < 1e-9;
    if (whole) printf("%8g", f);
    if (data) fprintf(data, "%g", f);
    for (int k = 0; k <= kLaws; ++k) {
      double ang = atan2(row[k][1], row[k][0]) * 180 / M_PI;
      if (whole && k < kLaws)
        printf(" | %6.2f (%5.3f)    ", ang, row[k][0] / kK);
      if (whole && k == kLaws) printf(" | %6.2f", ang);
      if (data) fprintf(data, " %g %g", ang, row[k][0] / kK);
    }
    if (whole) printf("\n");
    if (data) fprintf(data, "\n");
  }
  if (data) fclose(data);
  return 0;
}
