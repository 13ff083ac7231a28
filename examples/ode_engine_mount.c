// An ordinary ODE program — a world with gravity and a 150 kg block (an
// engine) — that gets a SID engine mount in fifteen added lines, each
// marked "// SID". Without them the block falls for ever; with them it
// drops onto the mount, rings down, and rests on it. After 2 s the program
// prints the mount's static force and exits 0 if it carries the weight
// within 1%.
//
// Build against an installed sidcar (README "Installing"):
//   cc ode_engine_mount.c $(pkg-config --cflags --libs sidcar)
// or a CMake project with find_package(sidcar) and sidcar::sidcar (in this
// tree: the target ode_engine_mount, tests/ode).
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/ode_sid.h" // SID

int main(void) {
  dInitODE2(0);
  dWorldID world = dWorldCreate();
  const double g = 9.81, mass = 150.0, dt = 1e-3;
  dWorldSetGravity(world, 0, 0, -g);
  dBodyID engine = dBodyCreate(world);
  dMass m;
  dMassSetBoxTotal(&m, mass, 0.6, 0.5, 0.4);
  dBodySetMass(engine, &m);
  dBodySetPosition(engine, 0, 0, 0.5); // bottom face at z = 0.3 m

  // A rubber mount under the block: 200 kN/m, 20 kN m/rad, tg(phi) = 0.2,
  // omega_1 = omega_2 = 2 1/s, from the world at (0, 0, 0.3) to the block.
  scSidParams axial = sc_sid_default(2e5, 0.2, 2.0);    // SID
  scSidParams torsion = sc_sid_default(2e4, 0.2, 2.0);  // SID
  scBushingDef def = {.body1 = 0, .body2 = engine,      // SID
                      .pos1 = {0, 0, 0.3}, .quat1 = {1, 0, 0, 0}}; // SID
  for (int c = 0; c < 6; ++c)                            // SID
    def.channel[c] = c < 3 ? &axial : &torsion;          // SID
  sc_ode_bushing_frame2_from_frame1(&def);               // SID
  scOdeBushing mount;                                    // SID
  scError err = {{0}};                                   // SID
  if (!sc_ode_bushing_init(&mount, &def, &err)) {        // SID
    fprintf(stderr, "ode_engine_mount: %s\n", err.message); // SID
    return 2;                                            // SID
  }                                                      // SID

  for (int i = 0; i < 2000; ++i) { // 2 s
    sc_ode_bushing_apply(&mount, dt); // SID: before every step
    dWorldStep(world, dt);
  }

  double weight = mass * g;
  double force = mount.force_world[2]; // SID: what the mount holds up [N]
  printf("static mount force %.2f N, weight %.2f N (%+.3f%%), deflection "
         "%.3f mm\n", force, weight, 100.0 * (force / weight - 1.0),
         1e3 * mount.channel[2].x);
  dWorldDestroy(world);
  dCloseODE();
  return fabs(force / weight - 1.0) <= 0.01 ? 0 : 1;
}
