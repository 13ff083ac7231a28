// A slider between a pitching body and a carrier far from its centre of
// mass (a car body on a prismatic suspension): scSliderFrame's rate is the
// time derivative of the slider position; ODE's dJointGetSliderPositionRate
// is not (it leaves out the rotation terms). A damper fed with the true
// rate only takes energy out.
#include <ode/ode.h>
#include <stdio.h>

#include "sidcar/ode_sid.h"
#include "../test.h"

typedef struct Rig {
  dWorldID w;
  dBodyID body, carrier;
  dJointID slider;
} Rig;

static Rig make_rig(void) {
  Rig r;
  r.w = dWorldCreate();
  dWorldSetGravity(r.w, 0, 0, 0);
  r.body = dBodyCreate(r.w);
  r.carrier = dBodyCreate(r.w);
  dMass m;
  dMassSetBoxTotal(&m, 950.0, 4.0, 1.7, 1.4);
  dBodySetMass(r.body, &m);
  dMassSetBoxTotal(&m, 28.0, 0.3, 0.3, 0.3);
  dBodySetMass(r.carrier, &m);
  dBodySetPosition(r.body, 0, 0, 0.55);
  dBodySetPosition(r.carrier, 1.3, 0.7, 0.3); // front-left corner
  r.slider = dJointCreateSlider(r.w, 0);
  dJointAttach(r.slider, r.carrier, r.body);
  dJointSetSliderAxis(r.slider, 0, 0, 1);
  // Pitch and roll with a bounce of the carrier.
  dBodySetAngularVel(r.body, 0.2, 0.8, 0.0);
  dBodySetLinearVel(r.carrier, 0.0, 0.0, 0.3);
  return r;
}

static void test_rate_is_the_derivative_of_the_position(void) {
  Rig r = make_rig();
  scSliderFrame f;
  sc_slider_frame_init(&f, r.slider);
  const double h = 1e-4;
  double worst = 0.0, worst_ode = 0.0, scale = 0.0;
  double x_prev, v, x, v_next;
  sc_slider_frame_read(&f, &x_prev, &v);
  for (int i = 0; i < 2000; ++i) {
    double v_ode = dJointGetSliderPositionRate(r.slider);
    dWorldStep(r.w, h);
    sc_slider_frame_read(&f, &x, &v_next);
    // Over a step the position changes by the mean of the two rates.
    double fd = (x - x_prev) / h, mean = 0.5 * (v + v_next);
    worst = fmax(worst, fabs(fd - mean));
    worst_ode = fmax(worst_ode, fabs(fd - v_ode));
    scale = fmax(scale, fabs(fd));
    x_prev = x;
    v = v_next;
  }
  printf("  |dx/dt - rate|: frame %.2g m/s, ODE's %.2g m/s (rates up to "
         "%.2g m/s)\n", worst, worst_ode, scale);
  ENSURE(worst < 1e-3 * scale);
  ENSURE(worst_ode > 0.1 * scale); // the bug this guards against
  dWorldDestroy(r.w);
}

static double kinetic(dBodyID b) {
  dMass m;
  dBodyGetMass(b, &m);
  const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
  const dReal *R = dBodyGetRotation(b);
  double wb[3], e = 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i)
    wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e += 0.5 * wb[i] * m.I[i * 4 + j] * wb[j];
  return e;
}

static void test_damper_only_dissipates(void) {
  Rig r = make_rig();
  scSliderFrame f;
  sc_slider_frame_init(&f, r.slider);
  const double c = 1800.0, h = 1e-4;
  double e_prev = kinetic(r.body) + kinetic(r.carrier), rises = 0.0;
  for (int i = 0; i < 5000; ++i) {
    double x, v;
    sc_slider_frame_read(&f, &x, &v);
    dJointAddSliderForce(r.slider, -c * v);
    dWorldStep(r.w, h);
    double e = kinetic(r.body) + kinetic(r.carrier);
    if (e > e_prev) rises = fmax(rises, (e - e_prev) / e_prev);
    e_prev = e;
  }
  printf("  largest energy rise in a step with the damper: %.2g of the "
         "energy\n", rises);
  // ODE's rotation update alone lets a free box's energy wander by ~1e-7
  // a step at this rate: a damper fed with ODE's own slider rate gains
  // energy by far more.
  ENSURE(rises < 1e-6);
  dWorldDestroy(r.w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_rate_is_the_derivative_of_the_position, filter);
  RUN_TEST(test_damper_only_dissipates, filter);
  dCloseODE();
  TEST_MAIN_END();
}
