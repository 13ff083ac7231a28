// Helpers shared by the ODE element tests: a one-DOF oscillator (a body on
// a slider to the world), peak detection, pseudo-random numbers.
#ifndef SIDCAR_TESTS_ODE_UTIL_H
#define SIDCAR_TESTS_ODE_UTIL_H

#include <math.h>
#include <ode/ode.h>

// A body of mass `mass` [kg] on a slider along world z, no gravity. Slider
// position 0 is the body at the origin.
typedef struct Slider1 {
  dWorldID world;
  dBodyID body;
  dJointID joint;
} Slider1;

static inline Slider1 slider1_create(double mass) {
  Slider1 s;
  s.world = dWorldCreate();
  dWorldSetGravity(s.world, 0, 0, 0);
  s.body = dBodyCreate(s.world);
  dMass m;
  dMassSetSphereTotal(&m, mass, 0.1);
  dBodySetMass(s.body, &m);
  dBodySetPosition(s.body, 0, 0, 0);
  s.joint = dJointCreateSlider(s.world, 0);
  dJointAttach(s.joint, s.body, 0);
  dJointSetSliderAxis(s.joint, 0, 0, 1);
  return s;
}

static inline void slider1_destroy(Slider1 *s) { dWorldDestroy(s->world); }

// Online detection of the positive maxima of a sampled signal, each refined
// by the parabola through the three samples around it.
typedef struct PeakFinder {
  double x0, x1; // the two previous samples
  double t1;     // time of the previous sample
  int n;         // samples seen
} PeakFinder;

// Feeds sample x at time t; returns 1 and the peak (value, time) when the
// previous sample was a positive maximum.
static inline int peak_feed(PeakFinder *p, double t, double x, double dt,
                            double *peak, double *t_peak) {
  int found = 0;
  if (p->n >= 2 && p->x1 > p->x0 && p->x1 >= x && p->x1 > 0.0) {
    double a = 0.5 * (p->x0 - 2.0 * p->x1 + x), b = 0.5 * (x - p->x0);
    double u = a < 0.0 ? -b / (2.0 * a) : 0.0; // offset in samples
    *peak = p->x1 + b * u + a * u * u;
    *t_peak = p->t1 + u * dt;
    found = 1;
  }
  p->x0 = p->x1;
  p->x1 = x;
  p->t1 = t;
  p->n++;
  return found;
}

// F0 sin(omega t) along world z on a body, t at the start of each step: a
// force callback for a scForceRegistry (a forced slider).
typedef struct SineForce {
  dBodyID body;
  double amplitude; // F0 [N]
  double omega;     // [rad/s]
  double t;         // [s]
} SineForce;

static inline void sine_force_apply(void *element, double dt) {
  SineForce *d = (SineForce *)element;
  dBodyAddForce(d->body, 0, 0, d->amplitude * sin(d->omega * d->t));
  d->t += dt;
}

// Deterministic pseudo-random numbers in [-1, 1) (xorshift64).
static inline double test_rnd(unsigned long long *state) {
  *state ^= *state << 13;
  *state ^= *state >> 7;
  *state ^= *state << 17;
  return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

#endif
