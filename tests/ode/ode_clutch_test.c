// The clutch's ODE face on two free-floating bodies (no hinges, no
// gravity): it locks in I1 I2 dw / (C (I1 + I2)), conserves the angular
// momentum and dissipates the kinetic energy lost; destroy removes the
// motor.
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/clutch.h"
#include "test.h"

static dBodyID disc(dWorldID w, double i_axial) {
  dBodyID b = dBodyCreate(w);
  dMass m;
  dMassSetZero(&m);
  dMassSetParameters(&m, 1.0, 0, 0, 0, 0.5 * i_axial, 0.5 * i_axial, i_axial,
                     0, 0, 0);
  dBodySetMass(b, &m);
  return b;
}

static void test_free_bodies_lock(void) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  const double i1 = 0.3, i2 = 0.1, cap = 30.0, dt = 1e-4;
  dBodyID b1 = disc(w, i1), b2 = disc(w, i2);
  dBodySetAngularVel(b1, 0, 0, 60.0);
  dBodySetAngularVel(b2, 0, 0, -20.0);
  const double axis[3] = {0, 0, 1};
  scOdeClutch c;
  const char *why = "";
  ENSURE(sc_ode_clutch_init(&c, w, b1, b2, axis, 1e-6, &why));
  double t_lock = -1.0;
  for (int i = 1; i <= 3000; ++i) {
    sc_ode_clutch_before_step(&c, cap);
    dWorldStep(w, dt);
    sc_ode_clutch_after_step(&c, dt);
    if (t_lock < 0.0 && c.state.locked > 0.5) t_lock = i * dt;
  }
  double want = i1 * i2 * 80.0 / (cap * (i1 + i2));
  double l = i1 * c.state.w1 + i2 * c.state.w2, l0 = i1 * 60.0 - i2 * 20.0;
  double ke0 = 0.5 * (i1 * 3600.0 + i2 * 400.0);
  double ke = 0.5 * (i1 * c.state.w1 * c.state.w1 + i2 * c.state.w2 * c.state.w2);
  printf("  locked at %.5f s (%.5f), speeds %.9f %.9f rad/s, momentum %.12f "
         "(%.12f), work %.9f J, KE loss %.9f J\n", t_lock, want, c.state.w1,
         c.state.w2, l, l0, c.state.dissipated, ke0 - ke);
  ENSURE_REL(t_lock, want, 0.02);
  ENSURE_REL(l, l0, 1e-9);
  ENSURE_REL(c.state.dissipated, ke0 - ke, 1e-9);
  sc_ode_clutch_destroy(&c);
  ENSURE(c.motor == 0);
  // Without the motor the bodies no longer interact.
  dBodySetAngularVel(b1, 0, 0, 10.0);
  dWorldStep(w, dt);
  ENSURE_NEAR(dBodyGetAngularVel(b2)[2], c.state.w2, 1e-12);
  ENSURE(!sc_ode_clutch_init(&c, w, b1, b1, axis, 1e-6, &why));
  dWorldDestroy(w);
}

// A brake: body 1 = 0 (the world), a wheel on a hinge to the world. Below
// capacity it holds, above it slips at (T - C)/I, and at capacity 0 the
// motor is disabled (no row: the rate is untouched).
static void test_world_brake(void) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  const double i = 0.8, dt = 1e-4, cap = 300.0;
  dBodyID wheel = disc(w, i);
  dJointID hinge = dJointCreateHinge(w, 0);
  dJointAttach(hinge, wheel, 0);
  dJointSetHingeAxis(hinge, 0, 0, 1);
  const double axis[3] = {0, 0, 1};
  scOdeClutch c;
  const char *why = "";
  ENSURE(sc_ode_clutch_init(&c, w, 0, wheel, axis, 1e-6, &why));
  ENSURE(!dJointIsEnabled(c.motor));
  dBodySetAngularVel(wheel, 0, 0, 40.0);
  for (int n = 0; n < 100; ++n) { // released: free
    sc_ode_clutch_before_step(&c, 0.0);
    ENSURE(!dJointIsEnabled(c.motor));
    dBodyAddTorque(wheel, 0, 0, 0.0);
    dWorldStep(w, dt);
    sc_ode_clutch_after_step(&c, dt);
  }
  ENSURE(c.state.w2 == 40.0 && c.state.w1 == 0.0 && c.state.torque == 0.0);
  double worst = 0.0;
  for (int n = 0; n < 1000; ++n) { // 100 N m drive against C: slips
    double w0 = c.state.w2;
    sc_ode_clutch_before_step(&c, cap);
    ENSURE(dJointIsEnabled(c.motor));
    dBodyAddTorque(wheel, 0, 0, 100.0);
    dWorldStep(w, dt);
    sc_ode_clutch_after_step(&c, dt);
    worst = fmax(worst, fabs((c.state.w2 - w0) / dt - (100.0 - cap) / i));
  }
  printf("  world brake: slips at (T - C)/I to %.2g rad/s^2, torque %.9f "
         "N m, rate %.9f rad/s (15)\n", worst, c.state.torque, c.state.w2);
  ENSURE(worst < 1e-8);
  ENSURE_NEAR(c.state.torque, -cap, 1e-9);
  ENSURE_NEAR(c.state.w2, 40.0 - 250.0 * 0.1, 1e-9);
  for (int n = 0; n < 1000; ++n) { // stops, then holds 100 N m
    sc_ode_clutch_before_step(&c, cap);
    dBodyAddTorque(wheel, 0, 0, 100.0);
    dWorldStep(w, dt);
    sc_ode_clutch_after_step(&c, dt);
  }
  printf("  held: slip %.2g rad/s, torque %.9f N m\n", c.state.slip,
         c.state.torque);
  ENSURE(c.state.locked == 1.0);
  ENSURE_NEAR(c.state.torque, -100.0, 1e-6);
  dWorldDestroy(w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_free_bodies_lock, filter);
  RUN_TEST(test_world_brake, filter);
  dCloseODE();
  TEST_MAIN_END();
}
