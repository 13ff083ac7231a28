// Issue 13's baselines (baselines.h): the same 30-hinge chain in ODE and
// in MuJoCo (libmujoco-dev, a benchmark-only dependency: without it the
// build has SIDCAR_HAVE_MUJOCO unset and the bench says so).
#include "baselines.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ode/ode.h>
#ifdef SIDCAR_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

enum { kBodies = 30 };
static const double kMass = 0.3;    // each box [kg]
static const double kLength = 0.1;  // along the chain [m]
static const double kWidth = 0.02;  // across [m]
static const double kDt = 1e-4;     // the car's step [s]

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double bench_ode_chain_step_s(int repeats, long steps) {
  dInitODE2(0); // its own use of ODE (the sims' may have closed it)
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, -9.81);
    dBodyID prev = 0;
    for (int i = 0; i < kBodies; ++i) {
      dBodyID b = dBodyCreate(w);
      dMass m;
      dMassSetBoxTotal(&m, kMass, kLength, kWidth, kWidth);
      dBodySetMass(b, &m);
      dBodySetPosition(b, kLength * i + 0.5 * kLength, 0, 0);
      dJointID j = dJointCreateHinge(w, 0);
      dJointAttach(j, b, prev);
      dJointSetHingeAnchor(j, kLength * i, 0, 0);
      dJointSetHingeAxis(j, 0, 1, 0);
      prev = b;
    }
    double t0 = now();
    for (long k = 0; k < steps; ++k) dWorldStep(w, kDt);
    best = fmin(best, (now() - t0) / (double)steps);
    dWorldDestroy(w);
  }
  dCloseODE();
  return best;
}

#ifdef SIDCAR_HAVE_MUJOCO
// The chain in MJCF: each body nested in the one before, its hinge at its
// origin, its box centred half a length on; no collisions (contype 0), as
// the ODE chain has none.
static char *chain_mjcf(void) {
  size_t cap = 4096 + (size_t)kBodies * 512, n = 0;
  char *x = malloc(cap);
  if (!x) return NULL;
  n += (size_t)snprintf(x + n, cap - n,
                        "<mujoco model=\"chain30\">\n"
                        "  <option timestep=\"%g\" gravity=\"0 0 -9.81\"/>\n"
                        "  <worldbody>\n", kDt);
  for (int i = 0; i < kBodies; ++i)
    n += (size_t)snprintf(
        x + n, cap - n,
        "<body pos=\"%g 0 0\"><joint type=\"hinge\" axis=\"0 1 0\"/>"
        "<geom type=\"box\" size=\"%g %g %g\" pos=\"%g 0 0\" mass=\"%g\" "
        "contype=\"0\" conaffinity=\"0\"/>\n",
        i ? kLength : 0.0, 0.5 * kLength, 0.5 * kWidth, 0.5 * kWidth,
        0.5 * kLength, kMass);
  for (int i = 0; i < kBodies; ++i) n += (size_t)snprintf(x + n, cap - n, "</body>");
  snprintf(x + n, cap - n, "\n  </worldbody>\n</mujoco>\n");
  return x;
}

double bench_mujoco_tree_step_s(int repeats, long steps, char *why,
                                size_t why_size) {
  char *xml = chain_mjcf();
  mjVFS *vfs = malloc(sizeof *vfs); // about 2 MB: not on the stack
  if (!xml || !vfs) {
    snprintf(why, why_size, "out of memory");
    free(xml);
    free(vfs);
    return NAN;
  }
  mj_defaultVFS(vfs);
  int len = (int)strlen(xml);
  mjModel *m = NULL;
  char error[1000] = "";
  if (mj_makeEmptyFileVFS(vfs, "chain30.xml", len) == 0) {
    memcpy(vfs->filedata[mj_findFileVFS(vfs, "chain30.xml")], xml,
           (size_t)len);
    m = mj_loadXML("chain30.xml", vfs, error, (int)sizeof error);
  }
  mj_deleteVFS(vfs);
  free(vfs);
  free(xml);
  if (!m || m->nbody != kBodies + 1 || m->nv != kBodies) {
    snprintf(why, why_size, "MuJoCo %s refused the chain: %s",
             mj_versionString(), m ? "not 30 bodies on 30 dofs" : error);
    if (m) mj_deleteModel(m);
    return NAN;
  }
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    mjData *d = mj_makeData(m);
    double t0 = now();
    for (long k = 0; k < steps; ++k) mj_step(m, d);
    best = fmin(best, (now() - t0) / (double)steps);
    mj_deleteData(d);
  }
  mj_deleteModel(m);
  snprintf(why, why_size, "MuJoCo %s", mj_versionString());
  return best;
}
#else
double bench_mujoco_tree_step_s(int repeats, long steps, char *why,
                                size_t why_size) {
  (void)repeats;
  (void)steps;
  snprintf(why, why_size, "missing: this build has no MuJoCo (Debian "
                          "libmujoco-dev, found by CMake when installed)");
  return NAN;
}
#endif
