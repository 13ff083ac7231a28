// SID on a joint axis: a hinge that winds up several turns (the angle must
// not wrap at pi), the sign of what the element applies, settling, invalid
// joints and parameters, and the force registry's bookkeeping.
#include <ode/ode.h>

#include "ode_util.h"
#include "sidcar/ode_sid.h"
#include "test.h"

// A flywheel (isotropic inertia I) on a hinge about z to the world, with a
// lossless torsion SID of stiffness k, spun up from rest at angle 0 with
// omega_0: it winds up A = omega_0 / omega_n = 20 rad (over three turns)
// and comes back. dJointGetHingeAngle wraps at +-pi six times on the way;
// the element's continuous angle must follow (it is checked against the
// integral of the rate), and the peak must be A within the step's error
// (symplectic Euler's amplitude error, omega_n dt / 2 = 3e-4 relative).
// The continuous angle equals the sum of the steps' turns to round-off.
static void test_hinge_winds_up_several_turns(void) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  dBodyID body = dBodyCreate(w);
  dMass m;
  dMassSetSphereTotal(&m, 2.0, 0.1);
  dBodySetMass(body, &m);
  const double inertia = m.I[0];
  dJointID hinge = dJointCreateHinge(w, 0);
  dJointAttach(hinge, body, 0);
  dJointSetHingeAnchor(hinge, 0, 0, 0);
  dJointSetHingeAxis(hinge, 0, 0, 1);
  const double wn = 2.0 * M_PI, amp = 20.0; // 1 Hz, 20 rad
  scSidParams p = sc_sid_default(inertia * wn * wn, 0.0, 1.0);
  scOdeAxisSid e;
  scError err = {{0}};
  ENSURE(sc_ode_axis_sid_init(&e, hinge, &p, 0.0, &err));
  ENSURE(!e.slider);
  dBodySetAngularVel(body, 0, 0, amp * wn);
  const double dt = 1e-4;
  // ODE turns the body by the new rate (symplectic Euler) through its
  // normalised quaternion update q += dt/2 omega q, an angle of
  // 2 atan(omega dt / 2) per step: their sum is the continuous angle the
  // element must read.
  double integral = 0.0, xmax = 0.0, x = 0.0, dev = 0.0;
  int wraps = 0;
  double raw_prev = dJointGetHingeAngle(hinge);
  for (int i = 0; i < 5000; ++i) { // half a period: out and back
    sc_ode_axis_sid_apply(&e, dt);
    x = e.channel.x;
    if (x > xmax) xmax = x;
    if (fabs(x - integral) > dev) dev = fabs(x - integral);
    dWorldStep(w, dt);
    integral += 2.0 * atan(0.5 * dt * dJointGetHingeAngleRate(hinge));
    double raw = dJointGetHingeAngle(hinge);
    if (fabs(raw - raw_prev) > M_PI) ++wraps;
    raw_prev = raw;
  }
  printf("  peak %.4f rad (expected %.4f), %d wraps of the raw angle, max "
         "|x - integral of rate| = %.1e rad, end %.2e rad\n",
         xmax, amp, wraps, dev, x);
  ENSURE(wraps >= 6);
  ENSURE_REL(xmax, amp, 1e-3);
  ENSURE(dev < 1e-9 * amp);
  ENSURE(fabs(x) < 1e-2 * amp); // came back
  dWorldDestroy(w);
}

// The element pushes back: a slider pulled to +x gets a force along -axis
// on its first body, and the channel records it; settle at a deflection
// makes y zero and the moving average the deflection.
static void test_slider_sign_and_settle(void) {
  Slider1 s = slider1_create(1.0);
  scSidParams p = sc_sid_default(1000.0, 0.2, 2.0);
  scOdeAxisSid e;
  scError err = {{0}};
  ENSURE(sc_ode_axis_sid_init(&e, s.joint, &p, 0.001, &err));
  ENSURE(e.slider);
  dBodySetPosition(s.body, 0, 0, 0.011);
  sc_ode_axis_sid_apply(&e, 1e-3);
  ENSURE_NEAR(e.channel.x, 0.010, 1e-15);
  ENSURE_NEAR(e.channel.spring, 10.0, 1e-12);
  const dReal *f = dBodyGetForce(s.body);
  ENSURE_NEAR(f[2], -10.0, 1e-12);
  ENSURE(f[0] == 0.0 && f[1] == 0.0);
  sc_ode_axis_sid_settle(&e);
  ENSURE(e.state.y == 0.0);
  ENSURE_NEAR(e.state.z * p.omega2, 0.010, 1e-15);
  slider1_destroy(&s);
}

static void test_invalid_joint_and_params_are_named(void) {
  dWorldID w = dWorldCreate();
  dBodyID body = dBodyCreate(w);
  dJointID ball = dJointCreateBall(w, 0);
  dJointAttach(ball, body, 0);
  scSidParams p = sc_sid_default(1000.0, 0.2, 2.0);
  scOdeAxisSid e;
  scError err = {{0}};
  ENSURE(!sc_ode_axis_sid_init(&e, ball, &p, 0.0, &err));
  ENSURE(strstr(err.message, "hinge or a slider") != NULL);
  ENSURE(!sc_ode_axis_sid_init(&e, 0, &p, 0.0, &err));
  ENSURE(strstr(err.message, "joint is 0") != NULL);
  dJointID hinge = dJointCreateHinge(w, 0);
  dJointAttach(hinge, body, 0);
  scSidParams bad = p;
  bad.omega1 = -1.0;
  ENSURE(!sc_ode_axis_sid_init(&e, hinge, &bad, 0.0, &err));
  ENSURE(strstr(err.message, "axis sid (hinge): omega1") != NULL);
  ENSURE(!sc_ode_axis_sid_init(&e, hinge, NULL, 0.0, &err));
  ENSURE(!sc_ode_axis_sid_init(&e, hinge, &p, NAN, &err));
  ENSURE(strstr(err.message, "offset") != NULL);
  ENSURE(sc_ode_axis_sid_init(&e, hinge, &p, 0.0, &err));
  dWorldDestroy(w);
}

// Registry: entries apply in registration order, names and channels are
// copies / views as documented, bad arguments give -1.
typedef struct Logger {
  char *log;
  char tag;
  scChannel ch[2];
} Logger;

static void logger_apply(void *element, double dt) {
  Logger *l = element;
  size_t n = strlen(l->log);
  l->log[n] = l->tag;
  l->log[n + 1] = 0;
  l->ch[1].x += dt;
}

static void test_registry(void) {
  dWorldID w = dWorldCreate();
  Slider1 s = slider1_create(1.0);
  dBodyID other = dBodyCreate(w);
  scSidParams p = sc_sid_default(1000.0, 0.2, 2.0);
  scOdeAxisSid axis;
  scError err = {{0}};
  ENSURE(sc_ode_axis_sid_init(&axis, s.joint, &p, 0.0, &err));
  scBushingDef def;
  memset(&def, 0, sizeof def);
  def.body2 = other;
  def.quat1[0] = def.quat2[0] = 1.0;
  for (int c = 0; c < 6; ++c) def.channel[c] = &p;
  scOdeBushing bush;
  ENSURE(sc_ode_bushing_init(&bush, &def, &err));

  scForceRegistry *r = sc_force_registry_create();
  char log[64] = "";
  Logger a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  a.log = b.log = log;
  a.tag = 'a';
  b.tag = 'b';
  char name[8] = "first";
  const char *cn[2] = {"u", "w"};
  const scChannelKind kinds[2] = {SC_CHANNEL_ANGULAR, SC_CHANNEL_LINEAR};
  ENSURE(sc_force_registry_add(r, name, logger_apply, &a, a.ch, 2, cn, kinds) ==
         0);
  strcpy(name, "XXXX"); // the registry keeps its own copy
  ENSURE(sc_force_registry_add_axis_sid(r, "slider", &axis) == 1);
  ENSURE(sc_force_registry_add_bushing(r, "mount", &bush) == 2);
  for (int i = 0; i < 20; ++i) // grow past the first capacity
    ENSURE(sc_force_registry_add(r, "b", logger_apply, &b, NULL, 0, NULL,
                                 NULL) == 3 + i);
  ENSURE(sc_force_registry_add(r, NULL, logger_apply, &a, NULL, 0, NULL,
                               NULL) == -1);
  ENSURE(sc_force_registry_add(r, "x", NULL, &a, NULL, 0, NULL, NULL) == -1);
  ENSURE(sc_force_registry_add(r, "x", logger_apply, &a, NULL, 1, cn, NULL) ==
         -1);
  ENSURE(sc_force_registry_count(r) == 23);
  ENSURE(strcmp(sc_force_registry_name(r, 0), "first") == 0);
  ENSURE(strcmp(sc_force_registry_name(r, 2), "mount") == 0);
  ENSURE(sc_force_registry_channel_count(r, 0) == 2);
  ENSURE(sc_force_registry_channel_count(r, 1) == 1);
  ENSURE(sc_force_registry_channel_count(r, 2) == 6);
  ENSURE(sc_force_registry_channel_count(r, 3) == 0);
  ENSURE(strcmp(sc_force_registry_channel_name(r, 0, 1), "w") == 0);
  ENSURE(sc_force_registry_channel_kind(r, 0, 0) == SC_CHANNEL_ANGULAR);
  ENSURE(strcmp(sc_force_registry_channel_name(r, 1, 0), "x") == 0);
  ENSURE(sc_force_registry_channel_kind(r, 1, 0) == SC_CHANNEL_LINEAR);
  const char *bn[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int c = 0; c < 6; ++c) {
    ENSURE(strcmp(sc_force_registry_channel_name(r, 2, c), bn[c]) == 0);
    ENSURE(sc_force_registry_channel_kind(r, 2, c) ==
           (c < 3 ? SC_CHANNEL_LINEAR : SC_CHANNEL_ANGULAR));
    ENSURE(sc_force_registry_channel(r, 2, c) == &bush.channel[c]);
  }
  ENSURE(sc_force_registry_name(r, 23) == NULL);
  ENSURE(sc_force_registry_channel_name(r, 0, 2) == NULL);
  ENSURE(sc_force_registry_channel(r, -1, 0) == NULL);

  dBodySetPosition(s.body, 0, 0, 0.01);
  sc_force_registry_apply(r, 0.5);
  ENSURE(strlen(log) == 21 && log[0] == 'a' && log[1] == 'b');
  ENSURE(sc_force_registry_channel(r, 0, 1)->x == 0.5); // a view, not a copy
  ENSURE_NEAR(sc_force_registry_channel(r, 1, 0)->x, 0.01, 1e-15);
  sc_force_registry_destroy(r);
  sc_force_registry_destroy(NULL);
  slider1_destroy(&s);
  dWorldDestroy(w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_hinge_winds_up_several_turns, filter);
  RUN_TEST(test_slider_sign_and_settle, filter);
  RUN_TEST(test_invalid_joint_and_params_are_named, filter);
  RUN_TEST(test_registry, filter);
  dCloseODE();
  TEST_MAIN_END();
}
