// Issue 13's two baselines, timed in the benchmark's own run: the same 30
// bodies on 30 hinges (0.3 kg boxes 0.1 m long, each hinged about y at the
// end of the one before, the first at the world), hanging and swinging
// under gravity at dt = 1e-4 s, no contacts. ODE solves them as 150
// constraint rows in one island (maximal coordinates, dWorldStep), MuJoCo
// as a 30-dof kinematic tree (generalised coordinates, mj_step).
#ifndef SIDCAR_BENCH_BASELINES_H
#define SIDCAR_BENCH_BASELINES_H

#include <stddef.h>

// ODE's dWorldStep on the chain: the best of `repeats` runs of `steps`
// steps [s a step].
double bench_ode_chain_step_s(int repeats, long steps);

// MuJoCo's mj_step on the same chain as a hinge tree: the best of
// `repeats` runs of `steps` steps [s a step], or NAN with the reason in
// why (the build has no MuJoCo, or it refused the model).
double bench_mujoco_tree_step_s(int repeats, long steps, char *why,
                                size_t why_size);

#endif
