// Why the loader merges links on fixed joints (as MuJoCo does) instead of
// making ODE fixed joints: a body of N links glued by N-1 fixed joints
// against the same mass as one body, both falling and spinning freely.
// Prints the step cost ratio (glued / merged) and how far the glued chain
// drifts apart (constraint error), for dWorldStep.
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Runs `steps` of a world with n bodies glued (n > 1) or one body (n = 1);
// returns seconds per step and the largest distance error of the glue.
static double run(int n, int steps, double *drift) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, -9.81);
  dBodyID *b = calloc((size_t)n, sizeof *b);
  for (int i = 0; i < n; ++i) {
    b[i] = dBodyCreate(w);
    dMass m;
    dMassSetBoxTotal(&m, 20.0 / n, 0.1, 0.1, 0.1 * (n == 1 ? 20 : 1));
    dBodySetMass(b[i], &m);
    dBodySetPosition(b[i], 0, 0, n == 1 ? 0.95 : 0.1 * i);
    dBodySetAngularVel(b[i], 0.3, 2.0, 0.1);
  }
  for (int i = 1; i < n; ++i) {
    dJointID j = dJointCreateFixed(w, 0);
    dJointAttach(j, b[i], b[i - 1]);
    dJointSetFixed(j);
  }
  *drift = 0.0;
  double t0 = now_s();
  for (int s = 0; s < steps; ++s) {
    dWorldStep(w, 1e-4);
    for (int i = 1; i < n; ++i) {
      const dReal *p = dBodyGetPosition(b[i]), *q = dBodyGetPosition(b[i - 1]);
      double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                      (p[2] - q[2]) * (p[2] - q[2]));
      if (fabs(d - 0.1) > *drift) *drift = fabs(d - 0.1);
    }
  }
  double per = (now_s() - t0) / steps;
  dWorldDestroy(w);
  free(b);
  return per;
}

int main(int argc, char **argv) {
  int steps = argc > 1 ? atoi(argv[1]) : 20000;
  dInitODE2(0);
  double drift1, drift;
  double best1 = 1e9, best = 1e9;
  for (int r = 0; r < 5; ++r) { // best of 5: the machine is noisy
    double t1 = run(1, steps, &drift1);
    double tn = run(20, steps, &drift);
    if (t1 < best1) best1 = t1;
    if (tn < best) best = tn;
  }
  printf("fixed_joint_bench: 20 links, %d steps of 1e-4 s, best of 5\n", steps);
  printf("  merged into one body      %8.2f us/step  ratio 1.00\n", best1 * 1e6);
  printf("  glued by 19 fixed joints  %8.2f us/step  ratio %.1f, glue drift %.2g m\n",
         best * 1e6, best / best1, drift);
  dCloseODE();
  return 0;
}
