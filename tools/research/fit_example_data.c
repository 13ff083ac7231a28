// The data of docs/fit.md's worked example: sine tests of an engine mount
// as an elastomer test machine would report them, made here from a known
// SID element so the fit's answer can be checked: k = 3e5 N/m, tg = 0.18,
// omega_1 = omega_2 = 2 pi 0.05 1/s, a compression stop at 1.5 mm (coef
// 4e8 N/m^2, exp 2); frequencies 1, 3, 10, 30, 100 Hz, amplitudes 0.5, 1,
// 2 mm, preloads 0 and 1 mm; each driven from rest (the rig) for 8 /
// omega_1 at 1024 samples a cycle (a finer sampling than the fit's 512,
// as a continuous specimen is) and measured on its last cycles, then 1 %
// noise (seeded) on |K*| and on tg(phi). Build and run:
//   cc -O2 -Iinclude tools/research/fit_example_data.c build/libsidcar_sid.a \
//      build/libsidcar_base.a -lm -o /tmp/fit_data && \
//   /tmp/fit_data > examples/fit/mount_sine_tests.csv
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "sidcar/rig.h"

static uint64_t state = 88172645463325252ULL;
static double uniform(void) {
  state ^= state << 13;
  state ^= state >> 7;
  state ^= state << 17;
  return (double)(state >> 11) * 0x1.0p-53;
}
static double normal(void) {
  double u1 = uniform(), u2 = uniform();
  return sqrt(-2.0 * log(u1 > 0 ? u1 : 1e-300)) * cos(2.0 * M_PI * u2);
}

int main(void) {
  scSidParams p = sc_sid_default(3e5, 0.18, 2.0 * M_PI * 0.05);
  sc_sid_fill_defaults(&p);
  p.curve.compression = (scStop){true, 1.5e-3, 4e8, 2.0};
  static const double freqs[] = {1, 3, 10, 30, 100};
  static const double amps[] = {0.5e-3, 1e-3, 2e-3};
  static const double preloads[] = {0.0, 1e-3};
  printf("# Synthetic sine tests of an engine mount (tools/research/"
         "fit_example_data.c):\n# SID k = 3e5 N/m, tg = 0.18, omega1 = "
         "omega2 = 0.314 1/s, compression stop at 1.5 mm,\n# coef 4e8 "
         "N/m^2, exp 2; 1 %% noise on |K*| and tg(phi).\n");
  printf("f[Hz],X[m],preload[m],K[N/m],loss[deg]\n");
  for (int q = 0; q < 2; ++q)
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 5; ++k) {
        double f_hz = freqs[k], amp = amps[a];
        double settle = fmax(8.0 / p.omega1, 20.0 / f_hz);
        scRigSine g = {f_hz, amp, 0.0, 2.0 / f_hz, settle + 8.0 / f_hz,
                       1024.0 * f_hz};
        size_t n = sc_rig_sine_count(&g);
        double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
        double *v = malloc(n * sizeof *v), *f = malloc(n * sizeof *f);
        sc_rig_sine_fill(&g, t, x);
        for (size_t i = 0; i < n; ++i) x[i] += preloads[q];
        scError err = {{0}};
        scRigSummary s;
        if (!sc_rig_drive(&p, t, x, n, v, f, NULL, &err) ||
            !sc_rig_analyze(&p, t, x, f, n, settle, f_hz, &s, &err)) {
          fprintf(stderr, "%s\n", err.message);
          return 1;
        }
        double K = s.dynamic_stiffness * exp(0.01 * normal());
        double tg = tan(s.loss_angle_deg * M_PI / 180) * exp(0.01 * normal());
        printf("%g,%g,%g,%.6g,%.5g\n", f_hz, amp, preloads[q], K,
               atan(tg) * 180 / M_PI);
        free(t);
        free(x);
        free(v);
        free(f);
      }
  return 0;
}
