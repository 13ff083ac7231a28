// The 6-DOF SID bushing on ODE: the same force as the rig for prescribed
// motion (acceptance test 1), rates against finite differences (the right
// Jacobian convention), forces conjugate to the deflections, momentum of
// free bodies (test 4), a 170 deg twist about a skewed axis (test 6),
// frames, settling and invalid definitions.
#include <ode/ode.h>

#include "ode_util.h"
#include "rotation.h"
#include "sidcar/ode_sid.h"
#include "sidcar/rig.h"
#include "test.h"

static void normalised(double v[3]) {
  double l = sqrt(sc_vec3_dot(v, v));
  for (int i = 0; i < 3; ++i) v[i] /= l;
}

// The quaternion of angle [rad] about axis (normalised here).
static void axis_angle(double ax, double ay, double az, double angle,
                       double q[4]) {
  double n[3] = {ax, ay, az}, th[3];
  normalised(n);
  for (int i = 0; i < 3; ++i) th[i] = angle * n[i];
  sc_rot_exp_quat(th, q);
}

static dBodyID make_body(dWorldID w, double mass) {
  dBodyID b = dBodyCreate(w);
  dMass m;
  dMassSetBoxTotal(&m, mass, 0.4, 0.25, 0.15); // not a sphere: I anisotropic
  dBodySetMass(b, &m);
  return b;
}

// Puts `body` so that its frame (pos2, quat2) is at world pose (p, q), with
// that frame's origin moving at velocity vp and the body turning at omega.
static void place_body(dBodyID body, const double pos2[3],
                       const double quat2[4], const double p[3],
                       const double q[4], const double vp[3],
                       const double omega[3]) {
  double q2c[4], qb[4], Rb[9], rp[3], com[3], arm[3], wr[3], vcom[3];
  sc_quat_conj(quat2, q2c);
  sc_quat_mul(q, q2c, qb);
  sc_quat_to_matrix(qb, Rb);
  sc_rot_mul_v(Rb, pos2, rp);
  for (int i = 0; i < 3; ++i) {
    com[i] = p[i] - rp[i];
    arm[i] = com[i] - p[i];
  }
  sc_vec3_cross(omega, arm, wr);
  for (int i = 0; i < 3; ++i) vcom[i] = vp[i] + wr[i];
  dQuaternion dq = {qb[0], qb[1], qb[2], qb[3]};
  dBodySetQuaternion(body, dq);
  dBodySetPosition(body, com[0], com[1], com[2]);
  dBodySetLinearVel(body, vcom[0], vcom[1], vcom[2]);
  dBodySetAngularVel(body, omega[0], omega[1], omega[2]);
}

static void clear_accumulators(dBodyID b) {
  dBodySetForce(b, 0, 0, 0);
  dBodySetTorque(b, 0, 0, 0);
}

// A bushing from the world (frame 1 at a skewed pose) to a box, frame 2 at
// an offset in the box, all six channels with parameters p.
static scOdeBushing world_bushing(dBodyID body, const scSidParams *p) {
  scBushingDef def;
  memset(&def, 0, sizeof def);
  def.body1 = 0;
  def.body2 = body;
  def.pos1[0] = 0.3, def.pos1[1] = -0.2, def.pos1[2] = 0.5;
  axis_angle(1.0, 2.0, -1.0, 0.7, def.quat1);
  def.pos2[0] = 0.05, def.pos2[1] = 0.1, def.pos2[2] = -0.2;
  axis_angle(-2.0, 1.0, 1.0, 0.4, def.quat2);
  for (int c = 0; c < 6; ++c) def.channel[c] = p;
  scOdeBushing b;
  scError err = {{0}};
  if (!sc_ode_bushing_init(&b, &def, &err)) {
    fprintf(stderr, "%s\n", err.message);
    abort();
  }
  return b;
}

// Acceptance test 1: one channel of a bushing from the world to a body
// whose motion is prescribed (pose and velocity set before each apply; the
// element only reads them) gives the rig's force history for the same
// samples, with the rig's forward-difference velocity fed to ODE as the
// body's velocity, to 1e-9 of the peak force. channel 2: frame 2 moves
// along frame 1's z; channel 3: it turns about frame 1's x.
static void check_rig_equivalence(int channel, const scSidParams *params,
                                  const scRigSine *g) {
  size_t n = sc_rig_sine_count(g);
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
  double *v = malloc(n * sizeof *v), *f = malloc(n * sizeof *f);
  sc_rig_sine_fill(g, t, x);
  scError err = {{0}};
  ENSURE(sc_rig_drive(params, t, x, n, v, f, NULL, &err));

  dWorldID w = dWorldCreate();
  dBodyID body = make_body(w, 3.0);
  scOdeBushing b = world_bushing(body, params);
  double RA[9];
  sc_quat_to_matrix(b.def.quat1, RA);
  const double *pA = b.def.pos1, *qA = b.def.quat1;
  const double ex[3] = {1, 0, 0}, ez[3] = {0, 0, 1};
  double ax_x[3], ax_z[3];
  sc_rot_mul_v(RA, ex, ax_x);
  sc_rot_mul_v(RA, ez, ax_z);
  double fmax = 0.0, dmax = 0.0, dforce = 0.0, dother = 0.0;
  for (size_t i = 0; i + 1 < n; ++i) {
    double dt = t[i + 1] - t[i];
    double p[3], q[4], vp[3], om[3];
    if (channel == 2) { // translate along frame 1's z
      for (int k = 0; k < 3; ++k) {
        p[k] = pA[k] + x[i] * ax_z[k];
        vp[k] = v[i] * ax_z[k];
        om[k] = 0.0;
      }
      memcpy(q, qA, sizeof q);
    } else { // turn about frame 1's x
      double qr[4] = {cos(0.5 * x[i]), sin(0.5 * x[i]), 0.0, 0.0};
      sc_quat_mul(qA, qr, q);
      for (int k = 0; k < 3; ++k) {
        p[k] = pA[k];
        vp[k] = 0.0;
        om[k] = v[i] * ax_x[k];
      }
    }
    place_body(body, b.def.pos2, b.def.quat2, p, q, vp, om);
    sc_ode_bushing_apply(&b, dt);
    double fi = b.channel[channel].total;
    if (fabs(f[i]) > fmax) fmax = fabs(f[i]);
    if (fabs(fi - f[i]) > dmax) dmax = fabs(fi - f[i]);
    // what went on the body: the channel's force along -axis (or torque)
    const double *ax = channel == 2 ? ax_z : ax_x;
    const double *got = channel == 2 ? b.force_world : b.torque_world;
    const dReal *acc = channel == 2 ? dBodyGetForce(body) : NULL;
    for (int k = 0; k < 3; ++k) {
      double e = fabs(got[k] + f[i] * ax[k]);
      if (e > dforce) dforce = e;
      if (acc && fabs(acc[k] - got[k]) > dforce) dforce = fabs(acc[k] - got[k]);
    }
    for (int c = 0; c < 6; ++c)
      if (c != channel && fabs(b.channel[c].x) > dother)
        dother = fabs(b.channel[c].x);
    clear_accumulators(body);
  }
  printf("  channel %d: max |f - f_rig| / max |f_rig| = %.2e, applied %.2e, "
         "other channels' max |x| %.1e\n",
         channel, dmax / fmax, dforce / fmax, dother);
  ENSURE(dmax <= 1e-9 * fmax);
  ENSURE(dforce <= 1e-9 * fmax);
  ENSURE(dother < 1e-14);
  dWorldDestroy(w);
  free(t);
  free(x);
  free(v);
  free(f);
}

static void test_equivalence_with_rig(void) {
  // translation: the paper's appendix element (k1 = (2 pi 2)^2 400, stop
  // 2e6 (x - 0.03)^2, tg = 0.4, omega_1 = 0.2, omega_2 = 1e-4) and drive
  double ll = 2.0 * M_PI;
  scSidParams pz = sc_sid_default((ll * 2.0) * (ll * 2.0) * 400.0, 0.4, 0.2);
  pz.omega2 = 1e-4;
  pz.curve.compression = (scStop){true, 0.03, 2e6, 2.0};
  scRigSine gz = {20.0, 0.1, 0.0, 0.5, 1.0, 4096.0};
  check_rig_equivalence(2, &pz, &gz);
  // rotation: a torsion element with a stop, preloaded, 0.7 rad peaks
  scSidParams pr = sc_sid_default(500.0, 0.3, 2.0);
  pr.omega2 = 5.0;
  pr.curve.compression = (scStop){true, 0.3, 1e4, 2.0};
  scRigSine gr = {10.0, 0.6, 0.1, 0.3, 1.0, 4096.0};
  check_rig_equivalence(3, &pr, &gr);
}

// Prescribed motion: body i at q0_i exp(w_i t) (constant body-frame
// angular velocity w_i) and c0_i + u_i t. The bushing's rates must equal
// central differences of its deflections (error h^2 x''' + eps x / h):
// this checks d' and, through theta' = J_r^{-1} omega_rel_B, the right
// Jacobian convention, at relative rotations from 0.2 to 2.9 rad.
typedef struct Motion {
  double q0[4], w[3], c0[3], u[3];
} Motion;

static void set_motion(dBodyID b, const Motion *m, double t) {
  double th[3] = {m->w[0] * t, m->w[1] * t, m->w[2] * t}, dq[4], q[4], R[9];
  sc_rot_exp_quat(th, dq);
  sc_quat_mul(m->q0, dq, q);
  sc_quat_to_matrix(q, R);
  double ww[3];
  sc_rot_mul_v(R, m->w, ww); // world angular velocity
  dQuaternion oq = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, oq);
  dBodySetPosition(b, m->c0[0] + m->u[0] * t, m->c0[1] + m->u[1] * t,
                   m->c0[2] + m->u[2] * t);
  dBodySetLinearVel(b, m->u[0], m->u[1], m->u[2]);
  dBodySetAngularVel(b, ww[0], ww[1], ww[2]);
}

static void test_rates_match_finite_differences(void) {
  dWorldID w = dWorldCreate();
  dBodyID b1 = make_body(w, 2.0), b2 = make_body(w, 1.0);
  scSidParams p = sc_sid_default(1e4, 0.2, 2.0);
  const double start_angle[] = {0.2, 1.0, 2.0, 2.9};
  for (size_t a = 0; a < sizeof start_angle / sizeof start_angle[0]; ++a) {
    Motion m1 = {
        {1, 0, 0, 0}, {0.3, -0.8, 0.5}, {0.1, 0.2, 0.3}, {0.4, -0.1, 0.2}};
    Motion m2 = {
        {1, 0, 0, 0}, {-0.6, 0.2, 0.9}, {0.5, 0.1, 0.2}, {-0.3, 0.6, 0.1}};
    axis_angle(0.2, 1.0, 0.3, 0.5, m1.q0);
    double qr[4];
    axis_angle(1.0, -0.5, 2.0, start_angle[a], qr);
    sc_quat_mul(m1.q0, qr, m2.q0);
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = b1;
    def.body2 = b2;
    def.pos1[0] = 0.2, def.pos1[1] = 0.0, def.pos1[2] = -0.1;
    axis_angle(1.0, 1.0, 0.0, 0.3, def.quat1);
    def.pos2[0] = -0.2, def.pos2[1] = 0.1, def.pos2[2] = 0.0;
    axis_angle(0.0, 1.0, 1.0, -0.2, def.quat2);
    for (int c = 0; c < 6; ++c) def.channel[c] = &p;
    scOdeBushing b;
    scError err = {{0}};
    ENSURE(sc_ode_bushing_init(&b, &def, &err));
    const double h = 1e-6;
    for (double t = 0.0; t < 0.5; t += 0.1) {
      double x[6], v[6], xp[6], xm[6], dummy[6];
      set_motion(b1, &m1, t);
      set_motion(b2, &m2, t);
      sc_ode_bushing_deflection(&b, x, v);
      set_motion(b1, &m1, t + h);
      set_motion(b2, &m2, t + h);
      sc_ode_bushing_deflection(&b, xp, dummy);
      set_motion(b1, &m1, t - h);
      set_motion(b2, &m2, t - h);
      sc_ode_bushing_deflection(&b, xm, dummy);
      double ang = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5]);
      ENSURE(ang < M_PI - 0.05);
      for (int c = 0; c < 6; ++c) {
        double fd = (xp[c] - xm[c]) / (2.0 * h);
        ENSURE_NEAR(v[c], fd, 1e-8);
      }
    }
  }
  dWorldDestroy(w);
}

// Forces conjugate to the deflections: after an apply, the power of what
// went on the two bodies, sum F.v + tau.omega, equals -sum_c total_c v_c;
// and the forces and their moments about the origin sum to zero.
static void test_power_and_balance(void) {
  dWorldID w = dWorldCreate();
  dBodyID b1 = make_body(w, 2.0), b2 = make_body(w, 1.0);
  scSidParams p = sc_sid_default(2e4, 0.3, 3.0);
  p.curve.compression = (scStop){true, 0.01, 1e7, 2.0};
  unsigned long long rng = 12345;
  for (int trial = 0; trial < 200; ++trial) {
    Motion m1, m2;
    double th1[3], th2[3];
    for (int i = 0; i < 3; ++i) {
      th1[i] = 1.5 * test_rnd(&rng);
      th2[i] = th1[i] + 0.9 * test_rnd(&rng);
      m1.w[i] = 3.0 * test_rnd(&rng);
      m2.w[i] = 3.0 * test_rnd(&rng);
      m1.c0[i] = 0.5 * test_rnd(&rng);
      m2.c0[i] = m1.c0[i] + 0.02 * test_rnd(&rng);
      m1.u[i] = test_rnd(&rng);
      m2.u[i] = test_rnd(&rng);
    }
    sc_rot_exp_quat(th1, m1.q0);
    sc_rot_exp_quat(th2, m2.q0);
    set_motion(b1, &m1, 0.0);
    set_motion(b2, &m2, 0.0);
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = b1;
    def.body2 = b2;
    def.quat1[0] = def.quat2[0] = 1.0;
    def.pos1[0] = 0.1;
    def.pos2[1] = -0.1;
    for (int c = 0; c < 6; ++c) def.channel[c] = &p;
    scOdeBushing b;
    scError err = {{0}};
    ENSURE(sc_ode_bushing_init(&b, &def, &err));
    for (int s = 0; s < 3; ++s) { // build some y so damping is on
      clear_accumulators(b1);
      clear_accumulators(b2);
      sc_ode_bushing_apply(&b, 1e-3);
    }
    double power = 0.0, gen = 0.0, scale = 0.0, fsum[3] = {0}, msum[3] = {0};
    double fscale = 0.0;
    dBodyID bodies[2] = {b1, b2};
    for (int k = 0; k < 2; ++k) {
      const dReal *F = dBodyGetForce(bodies[k]), *T = dBodyGetTorque(bodies[k]);
      const dReal *V = dBodyGetLinearVel(bodies[k]),
                  *W = dBodyGetAngularVel(bodies[k]);
      const dReal *X = dBodyGetPosition(bodies[k]);
      double f[3] = {F[0], F[1], F[2]}, x[3] = {X[0], X[1], X[2]}, xf[3];
      sc_vec3_cross(x, f, xf);
      for (int i = 0; i < 3; ++i) {
        power += F[i] * V[i] + T[i] * W[i];
        scale += fabs(F[i] * V[i]) + fabs(T[i] * W[i]);
        fsum[i] += F[i];
        msum[i] += xf[i] + T[i];
        fscale += fabs(F[i]) + fabs(xf[i]) + fabs(T[i]);
      }
    }
    for (int c = 0; c < 6; ++c) {
      gen += b.channel[c].total * b.channel[c].v;
      scale += fabs(b.channel[c].total * b.channel[c].v);
    }
    ENSURE_NEAR(power, -gen, 1e-13 * scale);
    for (int i = 0; i < 3; ++i) {
      ENSURE_NEAR(fsum[i], 0.0, 1e-15 * fscale);
      ENSURE_NEAR(msum[i], 0.0, 1e-15 * fscale);
    }
    clear_accumulators(b1);
    clear_accumulators(b2);
  }
  dWorldDestroy(w);
}

// Acceptance test 6: a bushing twisted by 170 deg (and 179.9 deg) about the
// skewed axis n = (1, 2, 3)/|.| of frame 1 reads rotation channels = angle
// n, and with equal linear rotational channels the torque on body2 is
// -k angle n in the world (J_r^{-T}(theta) theta = theta): angle between it
// and -n below 1e-6 rad, magnitude k angle.
static void test_twist_about_skewed_axis(void) {
  dWorldID w = dWorldCreate();
  dBodyID body = make_body(w, 5.0);
  const double k_rot = 800.0; // [N m/rad]
  scSidParams lin = sc_sid_default(1e5, 0.25, 2.0);
  scSidParams rot = sc_sid_default(k_rot, 0.25, 2.0);
  const double degrees[2] = {170.0, 179.9};
  for (int d = 0; d < 2; ++d) {
    scOdeBushing b = world_bushing(body, &lin);
    for (int c = 3; c < 6; ++c) b.def.channel[c] = &rot;
    double angle = degrees[d] * M_PI / 180.0, n[3] = {1, 2, 3}, qr[4], q[4];
    normalised(n);
    axis_angle(n[0], n[1], n[2], angle, qr);
    sc_quat_mul(b.def.quat1, qr, q);
    const double zero[3] = {0, 0, 0};
    place_body(body, b.def.pos2, b.def.quat2, b.def.pos1, q, zero, zero);
    sc_ode_bushing_apply(&b, 1e-3);
    for (int i = 0; i < 3; ++i) {
      ENSURE_NEAR(b.channel[3 + i].x, angle * n[i], 1e-12);
      ENSURE_NEAR(b.channel[i].x, 0.0, 1e-14);
    }
    double RA[9], nw[3];
    sc_quat_to_matrix(b.def.quat1, RA);
    sc_rot_mul_v(RA, n, nw); // the axis in the world
    double *tq = b.torque_world, mag = sqrt(sc_vec3_dot(tq, tq));
    double cosang = -sc_vec3_dot(tq, nw) / mag;
    double cross[3];
    sc_vec3_cross(tq, nw, cross);
    double ang = atan2(sqrt(sc_vec3_dot(cross, cross)) / mag, cosang);
    printf("  %.1f deg: torque %.6g N m (k angle %.6g), angle to -axis "
           "%.2e rad\n",
           degrees[d], mag, k_rot * angle, ang);
    ENSURE(ang < 1e-6);
    ENSURE_REL(mag, k_rot * angle, 1e-12);
    clear_accumulators(body);
  }
  dWorldDestroy(w);
}

// Total linear momentum sum m v and angular momentum sum (x m v + I omega)
// about the origin.
static void momentum(dBodyID *b, int n, double P[3], double L[3],
                     double *pscale, double *lscale) {
  for (int i = 0; i < 3; ++i) P[i] = L[i] = 0.0;
  *pscale = *lscale = 0.0;
  for (int k = 0; k < n; ++k) {
    dMass m;
    dBodyGetMass(b[k], &m);
    const dReal *x = dBodyGetPosition(b[k]), *v = dBodyGetLinearVel(b[k]);
    const dReal *om = dBodyGetAngularVel(b[k]), *R = dBodyGetRotation(b[k]);
    double R9[9], I[9], wb[3], Iwb[3], Iw[3], mv[3], xv[3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        R9[3 * i + j] = R[4 * i + j];
        I[3 * i + j] = m.I[4 * i + j];
      }
    double w3[3] = {om[0], om[1], om[2]}, x3[3] = {x[0], x[1], x[2]};
    sc_rot_tmul_v(R9, w3, wb);
    sc_rot_mul_v(I, wb, Iwb);
    sc_rot_mul_v(R9, Iwb, Iw); // I_world omega = R I R^T omega
    for (int i = 0; i < 3; ++i) mv[i] = m.mass * v[i];
    sc_vec3_cross(x3, mv, xv);
    for (int i = 0; i < 3; ++i) {
      P[i] += mv[i];
      L[i] += xv[i] + Iw[i];
      *pscale += fabs(mv[i]);
      *lscale += fabs(xv[i]) + fabs(Iw[i]);
    }
  }
}

// Three free bodies in a chain of two lossy bushings, no gravity, started
// with velocities, spins and deflections, for 4000 steps of dWorldStep.
// Returns the largest drift of P and L relative to their scales.
static void run_free_chain(int spheres, double dt, double *dp, double *dl) {
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, 0);
  dBodyID b[3];
  const double mass[3] = {1.0, 2.5, 1.5};
  for (int k = 0; k < 3; ++k) {
    b[k] = dBodyCreate(w);
    dMass m;
    if (spheres)
      dMassSetSphereTotal(&m, mass[k], 0.1);
    else
      dMassSetBoxTotal(&m, mass[k], 0.3, 0.2, 0.1);
    dBodySetMass(b[k], &m);
    dBodySetPosition(b[k], 0.4 * k, 0.05 * k, -0.03 * k);
  }
  scSidParams pt = sc_sid_default(2e4, 0.3, 3.0),
              pr = sc_sid_default(40.0, 0.3, 3.0);
  scOdeBushing bush[2];
  for (int j = 0; j < 2; ++j) {
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = b[j];
    def.body2 = b[j + 1];
    def.pos1[0] = 0.2, def.pos1[1] = 0.025;
    axis_angle(0.3, 1.0, 0.2, 0.4 * (j + 1), def.quat1);
    sc_ode_bushing_frame2_from_frame1(&def);
    for (int c = 0; c < 6; ++c) def.channel[c] = c < 3 ? &pt : &pr;
    scError err = {{0}};
    if (!sc_ode_bushing_init(&bush[j], &def, &err)) abort();
  }
  // initial motion: velocities, spins, and a twist of the last body
  const double v0[3][3] = {
      {0.3, -0.2, 0.1}, {-0.1, 0.4, 0.0}, {0.2, 0.1, -0.5}};
  const double w0[3][3] = {
      {2.0, -1.0, 3.0}, {-4.0, 0.5, 1.0}, {1.0, 6.0, -2.0}};
  for (int k = 0; k < 3; ++k) {
    dBodySetLinearVel(b[k], v0[k][0], v0[k][1], v0[k][2]);
    dBodySetAngularVel(b[k], w0[k][0], w0[k][1], w0[k][2]);
  }
  double q[4];
  axis_angle(1, 1, 1, 0.3, q);
  dQuaternion dq = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b[2], dq);
  double P0[3], L0[3], ps, ls, P[3], L[3];
  momentum(b, 3, P0, L0, &ps, &ls);
  double pmax = ps, lmax = ls;
  *dp = *dl = 0.0;
  const long steps = lround(4.0 / dt); // 4 s
  for (long s = 0; s < steps; ++s) {
    sc_ode_bushing_apply(&bush[0], dt);
    sc_ode_bushing_apply(&bush[1], dt);
    dWorldStep(w, dt);
    momentum(b, 3, P, L, &ps, &ls);
    if (ps > pmax) pmax = ps;
    if (ls > lmax) lmax = ls;
    for (int i = 0; i < 3; ++i) {
      if (fabs(P[i] - P0[i]) > *dp) *dp = fabs(P[i] - P0[i]);
      if (fabs(L[i] - L0[i]) > *dl) *dl = fabs(L[i] - L0[i]);
    }
  }
  *dp /= pmax;
  *dl /= lmax;
  dWorldDestroy(w);
}

// Acceptance test 4. The bushing's forces are internal and act on one line
// (f and -f at p_B, tau and -tau), so they change neither P nor L. ODE's
// step is symplectic Euler: v' = v + dt F/m, x' = x + dt v', and for a
// body with isotropic inertia omega' = omega + dt I^-1 tau. Then
// P' = P + dt sum F and L' = L + dt sum (x F + tau) about the origin, both
// exact for internal forces: only round-off is left, about eps per step
// and operation on the scales sum |m v|, sum |x m v| + |I omega|; over
// 4000 steps a random walk gives ~sqrt(4000) * 10 eps ~ 1.4e-13, required
// 1e-12. With anisotropic bodies ODE's rotation update is not exact: the
// gyroscopic term omega x (I omega) is taken explicitly and I_world at the
// step's start, an error of order dt^2 |omega|^2 |L| a step whatever the
// forces, so |dL| / |L| grows as dt T |omega|^2 (first order in dt). Internal
// bushing forces add nothing to it: the drift halves with the step (ratio
// 2, asserted within 1.7..2.3 for dt = 1e-3 against 5e-4 over the same
// 4 s), which a bushing that broke momentum conservation would not show
// (its error per unit time would not vanish with dt); P stays exact.
static void test_momentum_of_free_bodies(void) {
  double dp, dl;
  run_free_chain(1, 1e-3, &dp, &dl);
  printf("  spheres: max |dP| / sum|m v| = %.1e, max |dL| / scale = %.1e "
         "(bound 1e-12)\n",
         dp, dl);
  ENSURE(dp < 1e-12);
  ENSURE(dl < 1e-12);
  double dp2, dl2;
  run_free_chain(0, 1e-3, &dp, &dl);
  run_free_chain(0, 5e-4, &dp2, &dl2);
  printf("  boxes:   max |dP| / sum|m v| = %.1e, max |dL| / scale = %.1e at "
         "dt 1e-3, %.1e at 5e-4 (ratio %.2f: first order, ODE's rotation "
         "update)\n",
         dp, dl, dl2, dl / dl2);
  ENSURE(dp < 1e-12 && dp2 < 1e-12);
  ENSURE(dl / dl2 >= 1.7 && dl / dl2 <= 2.3);
}

// frame2_from_frame1 gives an undeflected bushing at any poses; settle
// makes the states rest there (zero force from the next apply at rest).
static void test_frames_and_settle(void) {
  dWorldID w = dWorldCreate();
  dBodyID b1 = make_body(w, 2.0), b2 = make_body(w, 1.0);
  double q[4];
  axis_angle(1, 2, 3, 2.0, q);
  dQuaternion dq = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b1, dq);
  dBodySetPosition(b1, 0.3, -0.4, 1.0);
  axis_angle(-1, 0, 2, 1.0, q);
  dQuaternion dq2 = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b2, dq2);
  dBodySetPosition(b2, 0.5, 0.2, 0.8);
  scSidParams p = sc_sid_default(1e4, 0.3, 2.0);
  scBushingDef def;
  memset(&def, 0, sizeof def);
  def.body1 = b1;
  def.body2 = b2;
  def.pos1[0] = 0.1, def.pos1[2] = -0.2;
  axis_angle(0, 1, 0, 0.5, def.quat1);
  sc_ode_bushing_frame2_from_frame1(&def);
  for (int c = 0; c < 6; ++c) def.channel[c] = &p;
  scOdeBushing b;
  scError err = {{0}};
  ENSURE(sc_ode_bushing_init(&b, &def, &err));
  double x[6], v[6];
  sc_ode_bushing_deflection(&b, x, v);
  for (int c = 0; c < 6; ++c) ENSURE_NEAR(x[c], 0.0, 1e-15);
  // deflect, settle, apply at rest: the moving average is the deflection,
  // y = 0, so the force is the spring's alone (damping exactly 0 at v = 0)
  dBodySetPosition(b2, 0.5, 0.2, 0.81);
  sc_ode_bushing_deflection(&b, x, v);
  sc_ode_bushing_settle(&b);
  for (int c = 0; c < 6; ++c) {
    ENSURE_NEAR(b.state[c].z * p.omega2, x[c], 1e-15);
    ENSURE(b.state[c].y == 0.0);
  }
  sc_ode_bushing_apply(&b, 1e-3);
  for (int c = 0; c < 6; ++c) {
    ENSURE(b.channel[c].damping == 0.0);
    ENSURE_NEAR(b.channel[c].spring, 1e4 * x[c], 1e-9);
    ENSURE_NEAR(b.state[c].y, 0.0, 1e-18);
  }
  dWorldDestroy(w);
}

static void test_invalid_definitions_are_named(void) {
  dWorldID w = dWorldCreate();
  dBodyID body = make_body(w, 1.0);
  scSidParams good = sc_sid_default(1e4, 0.2, 2.0), bad = good;
  bad.loss = -0.1;
  scBushingDef def;
  memset(&def, 0, sizeof def);
  def.body2 = body;
  def.quat1[0] = def.quat2[0] = 1.0;
  for (int c = 0; c < 6; ++c) def.channel[c] = &good;
  scOdeBushing b;
  scError err = {{0}};
  ENSURE(sc_ode_bushing_init(&b, &def, &err));

  scBushingDef d = def;
  d.channel[5] = &bad;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "bushing channel rz: loss") != NULL);
  d = def;
  d.channel[1] = NULL;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "bushing channel y") != NULL);
  d = def;
  d.body2 = 0;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "body2") != NULL);
  d = def;
  d.body1 = body;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "same body") != NULL);
  d = def;
  d.quat2[0] = 0.9;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "quat2") != NULL);
  d = def;
  d.pos1[2] = NAN;
  ENSURE(!sc_ode_bushing_init(&b, &d, &err));
  ENSURE(strstr(err.message, "pos1") != NULL);
  // nearly unit quaternions are accepted and normalised
  d = def;
  d.quat1[0] = 1.0 + 5e-7;
  ENSURE(sc_ode_bushing_init(&b, &d, &err));
  ENSURE(b.def.quat1[0] == 1.0);
  dWorldDestroy(w);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  dInitODE2(0);
  RUN_TEST(test_equivalence_with_rig, filter);
  RUN_TEST(test_rates_match_finite_differences, filter);
  RUN_TEST(test_power_and_balance, filter);
  RUN_TEST(test_twist_about_skewed_axis, filter);
  RUN_TEST(test_momentum_of_free_bodies, filter);
  RUN_TEST(test_frames_and_settle, filter);
  RUN_TEST(test_invalid_definitions_are_named, filter);
  dCloseODE();
  TEST_MAIN_END();
}
