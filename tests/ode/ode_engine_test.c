// The engine element (sidcar/ode_engine.h) on a slider-crank built by hand
// from plain ODE bodies and joints: crank on a hinge in the block (or the
// world), con-rods on the crank pins, pistons on sliders in the block.
// Motoring energy balance, firing and the idle governor, momentum on a
// free block, the hold, init errors.
#include <math.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/ode_engine.h"
#include "test.h"

// The mechanism: masses and inertias of vehicles/powertrain.urdf (pistons
// 0.30 kg, con-rods 0.45 kg with the COM 41 mm from the big end and
// 1.75e-3 kg m^2, crankshaft with flywheel 0.137 kg m^2; block 126.5 kg),
// every inertia isotropic (so no body's orientation needs setting and
// ODE's step has no gyroscopic term). Crank axis +y through the origin,
// cylinders along +z, 82 mm apart.
typedef struct Rig {
  dWorldID w;
  int ncyl;
  dBodyID block; // 0: the world
  dBodyID crank;
  dBodyID rod[SC_ENGINE_MAX_CYL], piston[SC_ENGINE_MAX_CYL];
  dJointID hinge, bore[SC_ENGINE_MAX_CYL];
  dBodyID all[2 + 2 * SC_ENGINE_MAX_CYL];
  double inertia[2 + 2 * SC_ENGINE_MAX_CYL];
  int nall;
  scOdeEngine e;
} Rig;

static const double kRodCom = 0.041, kRodI = 1.75e-3, kRodM = 0.45;
static const double kPistonM = 0.30, kPistonI = 1e-4;
static const double kCrankI = 0.137, kCrankM = 20.5;
static const double kBlockM = 126.5, kBlockI = 4.0;

static dBodyID body(Rig *r, double mass, double i, double x, double y,
                    double z) {
  dBodyID b = dBodyCreate(r->w);
  dMass m;
  dMassSetZero(&m);
  dMassSetParameters(&m, mass, 0, 0, 0, i, i, i, 0, 0, 0);
  dBodySetMass(b, &m);
  dBodySetPosition(b, x, y, z);
  r->all[r->nall] = b;
  r->inertia[r->nall++] = i;
  return b;
}

// An engine of `p` (its ncyl, firing order and geometry) at crank angle
// 0 (cylinder 1 at its firing TDC), at rest; a free block or the world.
static Rig *rig_create(const scEngineParams *p, bool free_block,
                       double gravity, scError *err) {
  Rig *r = calloc(1, sizeof *r);
  r->w = dWorldCreate();
  dWorldSetGravity(r->w, 0, 0, -gravity);
  r->ncyl = p->ncyl;
  // the crank pins' angles come from the engine model
  scEngine geo;
  const char *why;
  if (!sc_engine_init(&geo, p, &why)) {
    sc_error_set(err, "engine: %s", why);
    dWorldDestroy(r->w);
    free(r);
    return NULL;
  }
  double rr = geo.r, l = p->conrod;
  if (free_block) r->block = body(r, kBlockM, kBlockI, 0, 0, 0.1);
  r->crank = body(r, kCrankM, kCrankI, 0, 0, 0);
  r->hinge = dJointCreateHinge(r->w, 0);
  dJointAttach(r->hinge, r->crank, r->block);
  dJointSetHingeAnchor(r->hinge, 0, 0, 0);
  dJointSetHingeAxis(r->hinge, 0, 1, 0);
  for (int c = 0; c < r->ncyl; ++c) {
    double y = (c - 0.5 * (r->ncyl - 1)) * 0.082;
    double a = sc_engine_cyl_alpha(&geo, c, 0.0);
    // rotation about +y by a takes (0, 0, r) to (r sin a, 0, r cos a)
    double bx = rr * sin(a), bz = rr * cos(a);
    double h = rr * cos(a) + sqrt(l * l - rr * rr * sin(a) * sin(a));
    double u = kRodCom / l;
    r->rod[c] = body(r, kRodM, kRodI, bx + u * (0 - bx), y, bz + u * (h - bz));
    r->piston[c] = body(r, kPistonM, kPistonI, 0, y, h);
    dJointID big = dJointCreateHinge(r->w, 0);
    dJointAttach(big, r->rod[c], r->crank);
    dJointSetHingeAnchor(big, bx, y, bz);
    dJointSetHingeAxis(big, 0, 1, 0);
    // a ball at the piston pin: the planar loop needs no more rows
    dJointID small = dJointCreateBall(r->w, 0);
    dJointAttach(small, r->rod[c], r->piston[c]);
    dJointSetBallAnchor(small, 0, y, h);
    r->bore[c] = dJointCreateSlider(r->w, 0);
    dJointAttach(r->bore[c], r->piston[c], r->block);
    dJointSetSliderAxis(r->bore[c], 0, 0, 1);
  }
  if (!sc_ode_engine_init(&r->e, p, r->hinge, r->bore, err)) {
    dWorldDestroy(r->w);
    free(r);
    return NULL;
  }
  return r;
}

static void rig_destroy(Rig *r) {
  if (!r) return;
  dWorldDestroy(r->w);
  free(r);
}

static void rig_step(Rig *r, double dt, double t) {
  sc_ode_engine_apply(&r->e, dt, t);
  dWorldStep(r->w, dt);
}

static double kinetic(const Rig *r) {
  double k = 0.0;
  for (int i = 0; i < r->nall; ++i) {
    const dReal *v = dBodyGetLinearVel(r->all[i]);
    const dReal *w = dBodyGetAngularVel(r->all[i]);
    dMass m;
    dBodyGetMass(r->all[i], &m);
    k += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
         0.5 * r->inertia[i] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  }
  return k;
}

// Linear momentum P and angular momentum L about the origin.
static void momentum(const Rig *r, double P[3], double L[3]) {
  P[0] = P[1] = P[2] = L[0] = L[1] = L[2] = 0.0;
  for (int i = 0; i < r->nall; ++i) {
    const dReal *v = dBodyGetLinearVel(r->all[i]);
    const dReal *w = dBodyGetAngularVel(r->all[i]);
    const dReal *p = dBodyGetPosition(r->all[i]);
    dMass m;
    dBodyGetMass(r->all[i], &m);
    double mv[3] = {m.mass * v[0], m.mass * v[1], m.mass * v[2]};
    double pxmv[3] = {p[1] * mv[2] - p[2] * mv[1], p[2] * mv[0] - p[0] * mv[2],
                      p[0] * mv[1] - p[1] * mv[0]};
    for (int k = 0; k < 3; ++k) {
      P[k] += mv[k];
      L[k] += r->inertia[i] * w[k] + pxmv[k];
    }
  }
}

// The energy stored in a motored cylinder's gas relative to the start of
// intake, -int (p - p_ambient) dV, for p_exhaust = p_manifold (a function
// of the cycle angle then; as tests/engine/powertrain_test.c).
static double gas_potential(const scEngine *e, double phi, double pm) {
  double n = e->p.poly_n, v = sc_engine_volume(e, phi);
  double vt = e->v_clear, vb = e->v_clear + e->v_disp, w;
  if (phi < -M_PI) w = pm * (v - vt);
  else if (phi < M_PI)
    w = pm * (vb - vt) +
        pm * pow(vb, n) * (pow(v, 1 - n) - pow(vb, 1 - n)) / (1 - n);
  else w = pm * (vb - vt) + pm * (v - vb);
  return -(w - e->p.p_ambient * (v - vt));
}

static double gas_energy(const scOdeEngine *e) {
  double u = 0.0;
  for (int c = 0; c < e->eng.p.ncyl; ++c)
    u += gas_potential(&e->eng, sc_engine_cyl_phase(&e->eng, c, e->info.theta),
                       sc_engine_manifold(&e->eng, 0.0));
  return u;
}

static scEngineParams twin(void) {
  scEngineParams p = sc_engine_default();
  p.ncyl = 2; // a 360 degree twin: both pins at 0, firing every turn
  p.firing_order[0] = 1;
  p.firing_order[1] = 2;
  return p;
}

// Motoring from rest for `t_end` s at time step dt, the block = the
// world, no gravity: returns the residual of
//   starter work + friction work = kinetic energy gained + gas energy
// relative to the starter work, and prints the terms.
static double motoring_residual(double dt, double t_end, double *rpm) {
  scEngineParams p = twin();
  p.p_exhaust = p.p_manifold_idle; // the loop integral is 0 (motored)
  scError err = {{0}};
  Rig *r = rig_create(&p, false, 0.0, &err);
  if (!r) {
    fprintf(stderr, "%s\n", err.message);
    return INFINITY;
  }
  r->e.in.starter = true; // fuel off
  long n = lround(t_end / dt);
  double u0 = gas_energy(&r->e);
  for (long k = 0; k < n; ++k) rig_step(r, dt, k * dt);
  // the works are booked at the next apply: one more books the last step
  sc_ode_engine_apply(&r->e, dt, n * dt);
  double kin = kinetic(r), gas = gas_energy(&r->e) - u0;
  const scOdeEngineInfo *in = &r->e.info;
  double lhs = in->starter_work + in->friction_work;
  double rhs = kin + gas;
  *rpm = in->omega * 30.0 / M_PI;
  printf("  dt %.0e s: %.0f rpm after %.1f s: starter %.4f J + friction "
         "%.4f J = kinetic %.4f J + gas %.4f J (residual %.2e of the "
         "starter's); gas work booked %.4f J\n", dt, *rpm, t_end,
         in->starter_work, in->friction_work, kin, gas,
         (lhs - rhs) / in->starter_work, -in->gas_work);
  double res = (lhs - rhs) / in->starter_work;
  rig_destroy(r);
  return res;
}

// Motoring by the starter, fuel off, with friction: the starter's work
// plus the friction's (<= 0) is the kinetic energy gained plus the energy
// stored in the gas springs. ODE's semi-implicit Euler with the forces at
// the step's start (as the element applies them) is first order: the
// residual must be small at dt = 1e-4 s (the sim-level limit, 1%,
// docs/engine.md acceptance 2) and halve with dt (a residual that stayed
// would be a force or work the element got wrong, not the stepper).
static void test_motoring_energy_balance(void) {
  double rpm1, rpm2;
  double r1 = motoring_residual(1e-4, 0.5, &rpm1);
  double r2 = motoring_residual(5e-5, 0.5, &rpm2);
  printf("  residual ratio dt / (dt / 2): %.2f; extrapolated to dt = 0: "
         "%.1e\n", r1 / r2, 2 * r2 - r1);
  ENSURE(rpm1 > 150 && rpm1 < 300); // cranking speed
  ENSURE(fabs(r1) < 0.01);
  ENSURE(fabs(2 * r2 - r1) < 0.25 * fabs(r1));
}

// Fuel on at cranking speed: the engine fires and the idle governor takes
// it to its set point: within idle +- 30 rpm less than 2 s after the first
// firing (docs/engine.md, acceptance 4), an inline 4 on the world, the
// inputs of vehicles/engine_start.yaml.
static void test_fires_and_idles(void) {
  scEngineParams p = sc_engine_default();
  scError err = {{0}};
  Rig *r = rig_create(&p, false, 9.81, &err);
  if (!r) fprintf(stderr, "%s\n", err.message);
  ENSURE(r);
  const double dt = 1e-4, idle = p.idle_speed * 30 / M_PI;
  double last_out = 0.0, lo = 1e9, hi = -1e9;
  long n = lround(3.0 / dt);
  for (long k = 0; k < n; ++k) {
    double t = k * dt;
    r->e.in.starter = t >= 0.1 && t < 0.8;
    r->e.in.fuel = t >= 0.3;
    rig_step(r, dt, t);
    double rpm = r->e.info.omega * 30 / M_PI;
    if (fabs(rpm - idle) > 30) last_out = t;
    if (t > 2.5) lo = fmin(lo, rpm), hi = fmax(hi, rpm);
  }
  const scOdeEngineInfo *in = &r->e.info;
  printf("  first firing %.3f s, %ld firings, within %.0f +- 30 rpm from "
         "%.3f s (%.3f s after); 2.5-3 s: %.1f..%.1f rpm, fuel %.3f\n",
         in->first_firing_t, in->firings, idle, last_out,
         last_out - in->first_firing_t, lo, hi, in->out.fuel);
  ENSURE(in->firings > 0);
  ENSURE(in->first_firing_t >= 0.3);
  ENSURE(last_out - in->first_firing_t < 2.0);
  ENSURE(lo >= idle - 30 && hi <= idle + 30);
  ENSURE(in->out.fuel > 0 && in->out.fuel < p.gov_fuel_max);
  rig_destroy(r);
}

// A free block in zero gravity, the engine started and loaded by a dyno,
// for 0.8 s at time step dt. At each apply it checks what the element
// added (the bodies' force accumulators hold only that until dWorldStep):
// the crank gets (starter + friction + dyno) about its axis and the block
// minus (starter + friction), besides the gas forces' reactions on the
// head; every gas force pairs with its reaction on one line. So the added
// forces sum to 0 and their moment about any point is the dyno torque
// alone (reacted by the ground). Fills *b: the worst departures from
// these, the momenta after each step, the final rates.
typedef struct Balance {
  double f, m, crank, block, round; // worst departures
  double p, l, scale;               // momentum: |P|, |L - impulse|, I omega
  double pscale;                    // sum of the bodies' |m v| [N s]
  long steps;
  double w_block, w_crank;          // final rates about y [rad/s]
  long firings;
  double rpm;
} Balance;

static bool free_block_run(double dt, Balance *b) {
  memset(b, 0, sizeof *b);
  scEngineParams p = twin();
  scError err = {{0}};
  Rig *r = rig_create(&p, true, 0.0, &err);
  if (!r) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  r->e.in.starter = true;
  r->e.in.fuel = true;
  r->e.dyno = 5.0;
  double impulse = 0.0;
  long n = lround(0.8 / dt);
  for (long k = 0; k < n; ++k) {
    sc_ode_engine_apply(&r->e, dt, k * dt);
    const scOdeEngineInfo *in = &r->e.info;
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0}, size = 0.0;
    for (int i = 0; i < r->nall; ++i) {
      const dReal *f = dBodyGetForce(r->all[i]), *t = dBodyGetTorque(r->all[i]);
      const dReal *x = dBodyGetPosition(r->all[i]);
      double m[3] = {t[0] + x[1] * f[2] - x[2] * f[1],
                     t[1] + x[2] * f[0] - x[0] * f[2],
                     t[2] + x[0] * f[1] - x[1] * f[0]};
      for (int c = 0; c < 3; ++c) {
        F[c] += f[c];
        M[c] += m[c];
        size += fabs(t[c]) + fabs(f[c]) * (fabs(x[0]) + fabs(x[1]) +
                                           fabs(x[2]) + 1.0);
      }
    }
    // the block's torque less the moments of the gas reactions about its
    // centre: minus the crank's internal torque
    const dReal *xb = dBodyGetPosition(r->block);
    double tb[3];
    memcpy(tb, dBodyGetTorque(r->block), sizeof tb);
    for (int c = 0; c < r->ncyl; ++c) {
      dVector3 a;
      dJointGetSliderAxis(r->bore[c], a);
      const dReal *xp = dBodyGetPosition(r->piston[c]);
      double d[3] = {xp[0] - xb[0], xp[1] - xb[1], xp[2] - xb[2]};
      double f = in->out.force[c], fa[3] = {f * a[0], f * a[1], f * a[2]};
      tb[0] -= d[1] * fa[2] - d[2] * fa[1];
      tb[1] -= d[2] * fa[0] - d[0] * fa[2];
      tb[2] -= d[0] * fa[1] - d[1] * fa[0];
    }
    double internal = in->out.starter_torque + in->out.friction_torque;
    double td = in->dyno_torque;
    dVector3 ax; // the crank axis (y, up to the joints' error)
    dJointGetHingeAxis(r->hinge, ax);
    const dReal *tc = dBodyGetTorque(r->crank);
    double dc = 0.0, db = 0.0, dm = 0.0;
    for (int c = 0; c < 3; ++c) {
      dc += fabs(tc[c] - (internal + td) * ax[c]);
      db += fabs(tb[c] + internal * ax[c]);
      dm += fabs(M[c] - td * ax[c]);
    }
    b->f = fmax(b->f, fabs(F[0]) + fabs(F[1]) + fabs(F[2]));
    b->m = fmax(b->m, dm);
    b->crank = fmax(b->crank, dc);
    b->block = fmax(b->block, db);
    b->round = fmax(b->round, 1e-14 * size);
    dWorldStep(r->w, dt);
    impulse += td * dt;
    double P[3], L[3];
    momentum(r, P, L);
    b->p = fmax(b->p, fabs(P[0]) + fabs(P[1]) + fabs(P[2]));
    b->l = fmax(b->l, fabs(L[0]) + fabs(L[1] - impulse) + fabs(L[2]));
    b->scale = fmax(b->scale, kCrankI * fabs(in->omega));
    double pm = 0.0;
    for (int i = 0; i < r->nall; ++i) {
      dMass m;
      dBodyGetMass(r->all[i], &m);
      const dReal *v = dBodyGetLinearVel(r->all[i]);
      pm += m.mass * sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    b->pscale = fmax(b->pscale, pm);
  }
  b->steps = n;
  b->w_block = dBodyGetAngularVel(r->block)[1];
  b->w_crank = dBodyGetAngularVel(r->crank)[1];
  b->firings = r->e.info.firings;
  b->rpm = r->e.info.omega * 30 / M_PI;
  rig_destroy(r);
  return true;
}

// The forces the element adds on a free block balance (round-off: 1e-14
// of the sum of the magnitudes, forces times levers, that enter them),
// so the linear momentum stays 0 (to the round-off of ODE's update, 1e-15
// of the bodies' momenta a step) and the angular momentum of all bodies
// is the dyno's impulse. ODE's step with isotropic bodies changes L by
// exactly dt times the moment of all forces at the step's start, so what
// L departs by is the joint constraint forces' moment through the joints'
// position error: that drift grows as (omega dt)^2 (docs/engine.md), and
// so must this (a quarter at dt / 2: at least a third is asked), and be
// small against the crank's own angular momentum.
static void test_free_block_reaction(void) {
  Balance b1, b2;
  ENSURE(free_block_run(1e-4, &b1));
  ENSURE(free_block_run(5e-5, &b2));
  printf("  %.0f rpm, %ld firings: added forces sum <= %.1e N, their "
         "moment - dyno <= %.1e N m, crank torque %.1e, block reaction "
         "%.1e N m off (round-off bound %.1e); |P| <= %.1e N s\n", b1.rpm,
         b1.firings, b1.f, b1.m, b1.crank, b1.block, b1.round, b1.p);
  printf("  |L - dyno impulse| <= %.2e N m s at dt 1e-4 s, %.2e at 5e-5 s "
         "(ratio %.2f), against I_crank omega %.2f N m s; block %.3f rad/s, "
         "crank %.2f rad/s\n", b1.l, b2.l, b1.l / b2.l, b1.scale, b1.w_block,
         b1.w_crank);
  ENSURE(b1.firings > 0);
  ENSURE(b1.f <= b1.round && b1.m <= b1.round);
  ENSURE(b1.crank <= b1.round && b1.block <= b1.round);
  // round-off of the momentum sum, 1e-15 of its terms a step
  ENSURE(b1.p <= 1e-15 * b1.steps * b1.pscale);
  ENSURE(b1.l <= 1e-3 * b1.scale);
  ENSURE(b1.l >= 3.0 * b2.l);
  ENSURE(b1.w_block < 0 && b1.w_crank > 0); // the block turns against it
}

// Held, the crank stays still against a 100 N m torque from outside with
// the starter engaged, and nothing is applied or booked; let go, the
// starter turns it, and the hinge motor is off again.
static void test_hold_and_release(void) {
  scEngineParams p = twin();
  scError err = {{0}};
  Rig *r = rig_create(&p, false, 9.81, &err);
  ENSURE(r);
  const double dt = 1e-4;
  r->e.in.starter = true;
  sc_ode_engine_hold(&r->e, true);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    dBodyAddTorque(r->crank, 0, 100.0, 0);
    rig_step(r, dt, k * dt);
    worst = fmax(worst, fabs(dJointGetHingeAngleRate(r->hinge)));
  }
  ENSURE(worst < 1e-6);
  ENSURE(r->e.info.theta == 0.0 && r->e.info.starter_work == 0.0 &&
         r->e.info.out.starter_torque == 0.0);
  sc_ode_engine_hold(&r->e, false);
  ENSURE(dJointGetHingeParam(r->hinge, dParamFMax) == 0.0);
  for (int k = 0; k < 2000; ++k) rig_step(r, dt, 0.2 + k * dt);
  printf("  held against 100 N m: |omega| <= %.1e rad/s; released, the "
         "starter turns it %.3f rad in 0.2 s\n", worst, r->e.info.theta);
  ENSURE(r->e.info.theta > 0.5 && r->e.info.starter_work > 0.0);
  rig_destroy(r);
}

static void test_init_errors(void) {
  dWorldID w = dWorldCreate();
  dBodyID a = dBodyCreate(w), b = dBodyCreate(w), c = dBodyCreate(w);
  dJointID hinge = dJointCreateHinge(w, 0), slider = dJointCreateSlider(w, 0);
  dJointID wrong = dJointCreateSlider(w, 0), ball = dJointCreateBall(w, 0);
  dJointAttach(hinge, a, 0);
  dJointAttach(slider, b, 0);
  dJointAttach(wrong, c, a);
  dJointAttach(ball, a, 0);
  scEngineParams p = sc_engine_default();
  p.ncyl = 1;
  p.firing_order[0] = 1;
  static scOdeEngine e;
  scError err = {{0}};
  ENSURE(sc_ode_engine_init(&e, &p, hinge, (dJointID[]){slider}, &err));
  ENSURE(e.in.governor == 1.0 && e.info.first_firing_t == -1.0);
  ENSURE(!e.block_body && e.crank_body == a && e.piston[0] == b);
  struct {
    dJointID crank, bore;
    double cr;
    const char *msg;
  } cases[] = {
      {ball, slider, 10.5, "the crank joint is not a hinge"},
      {hinge, ball, 10.5, "cylinder 1: its joint is not a slider"},
      {hinge, wrong, 10.5,
       "cylinder 1: the slider's body 2 is not the block"},
      {hinge, slider, 0.5, "engine: compression_ratio must be > 1"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    p.compression_ratio = cases[i].cr;
    err.message[0] = 0;
    bool ok = sc_ode_engine_init(&e, &p, cases[i].crank,
                                 (dJointID[]){cases[i].bore}, &err);
    if (ok || !strstr(err.message, cases[i].msg) ||
        strncmp(err.message, "engine: ", 8) != 0) {
      fprintf(stderr, "  case %zu: %s\n", i, ok ? "accepted" : err.message);
      ENSURE(false);
    }
  }
  dWorldDestroy(w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_motoring_energy_balance, filter);
  RUN_TEST(test_fires_and_idles, filter);
  RUN_TEST(test_free_block_reaction, filter);
  RUN_TEST(test_hold_and_release, filter);
  RUN_TEST(test_init_errors, filter);
  dCloseODE();
  TEST_MAIN_END();
}
