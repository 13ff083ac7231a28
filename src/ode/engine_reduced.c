// The pistons and con-rods as reduced coordinates of the crank angle
// (sidcar/ode_engine_reduced.h, docs/engine.md "The reduced engine").
//
// Each part is a mass m at r(theta) in the block frame (the con-rod also
// turns by beta(theta) with inertia I about its COM). Relative to the
// block its acceleration is r'' omega^2 + r' alpha; the block's own motion
// (angular velocity w, angular acceleration wd, both in block axes) adds
// 2 w x r' omega + w x (w x d) + wd x d, d = r - r0, beyond what the
// block's ODE body does with the mass merged at r0. The force the part
// puts on block + crank is f = m (g - those accelerations) (- the gas
// force along the bore for a piston), at r; the merged mass's gravity at
// r0 is taken back. The generalised force on theta is f . r' (+ the
// rod's moment . beta' a); its alpha part is -J(theta) alpha, which the
// crank's inertia (own + J(theta), set here) takes implicitly, so the
// crank gets T = the rest; the block gets the whole wrench less T a plus
// J alpha_est a (what the crank's added inertia passes to it).
#include <math.h>
#include <string.h>

#include "sidcar/ode_engine_reduced.h"
#include "sidcar/pose.h"
#include "sidcar/vec3.h"

bool sc_ode_engine_reduced_init(scOdeEngineReduced *r, dJointID crank,
                                const scReducedCylinder cyl[], int ncyl,
                                scError *err) {
  memset(r, 0, sizeof *r);
  if (!crank || dJointGetType(crank) != dJointTypeHinge) {
    sc_error_set(err, "engine: the crank joint is not a hinge");
    return false;
  }
  r->crank = crank;
  r->crank_body = dJointGetBody(crank, 0);
  r->block_body = dJointGetBody(crank, 1);
  if (!r->crank_body || !r->block_body) {
    sc_error_set(err, "engine: a reduced engine's crank hinge needs the "
                      "crankshaft and the block (not the world)");
    return false;
  }
  if (ncyl < 1 || ncyl > SC_ENGINE_MAX_CYL) {
    sc_error_set(err, "engine: %d cylinders (1 to %d)", ncyl,
                 SC_ENGINE_MAX_CYL);
    return false;
  }
  r->ncyl = ncyl;
  for (int c = 0; c < ncyl; ++c) {
    r->cyl[c] = cyl[c];
    const char *why = "";
    if (!sc_slider_crank_init(&r->cyl[c].geom, &why)) {
      sc_error_set(err, "engine: cylinder %d: %s", c + 1, why);
      return false;
    }
  }
  dBodyGetMass(r->crank_body, &r->crank_mass);
  dVector3 a, ab;
  dJointGetHingeAxis(crank, a);
  dBodyVectorFromWorld(r->crank_body, a[0], a[1], a[2], ab);
  for (int i = 0; i < 3; ++i) r->crank_axis[i] = ab[i];
  return true;
}

// Block-frame vector to world (R v).
static void to_world(const dReal *R, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = R[4 * i] * v[0] + R[4 * i + 1] * v[1] + R[4 * i + 2] * v[2];
}

// World vector to block frame (R^T v).
static void to_block(const dReal *R, const dReal *v, double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = R[i] * v[0] + R[4 + i] * v[1] + R[8 + i] * v[2];
}

// Places a kinematic part at block-frame position x (velocity xd
// relative to the block) with orientation q0 turned by beta about the
// block-frame axis a (angular rate betad relative to the block).
static void place(dBodyID b, const dReal *P, const dReal *R,
                  const dReal *qb, const double x[3], const double xd[3],
                  const double q0[4], const double a[3], double beta,
                  double betad, const dReal *v, const dReal *w) {
  if (!b) return;
  double xw[3], xdw[3], aw[3], wx[3];
  to_world(R, x, xw);
  to_world(R, xd, xdw);
  to_world(R, a, aw);
  double wv[3] = {w[0], w[1], w[2]};
  sc_vec3_cross(wv, xw, wx);
  dBodySetPosition(b, P[0] + xw[0], P[1] + xw[1], P[2] + xw[2]);
  dBodySetLinearVel(b, v[0] + wx[0] + xdw[0], v[1] + wx[1] + xdw[1],
                    v[2] + wx[2] + xdw[2]);
  dBodySetAngularVel(b, w[0] + betad * aw[0], w[1] + betad * aw[1],
                     w[2] + betad * aw[2]);
  double h = 0.5 * beta, qr[4] = {cos(h), sin(h) * a[0], sin(h) * a[1],
                                  sin(h) * a[2]};
  double qbl[4] = {qb[0], qb[1], qb[2], qb[3]}, t[4], q[4];
  sc_quat_mul(qr, q0, t);
  sc_quat_mul(qbl, t, q);
  dQuaternion dq = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, dq);
}

// acc = the part's acceleration beyond the block's rigid motion with the
// mass at r0, without the alpha term: r'' omega^2 + 2 w x r' omega +
// w x (w x d) + wd x d.
static void part_acc(const double rd[3], const double rdd[3],
                     const double d[3], double omega, const double w[3],
                     const double wd[3], double acc[3]) {
  double wr[3], wd_d[3], w_d[3], ww_d[3];
  sc_vec3_cross(w, rd, wr);
  sc_vec3_cross(wd, d, wd_d);
  sc_vec3_cross(w, d, w_d);
  sc_vec3_cross(w, w_d, ww_d);
  for (int i = 0; i < 3; ++i)
    acc[i] = rdd[i] * omega * omega + 2.0 * wr[i] * omega + ww_d[i] +
             wd_d[i];
}

void sc_ode_engine_reduced_apply(scOdeEngineReduced *r, const double gas[],
                                 double dt, bool forces) {
  double theta = dJointGetHingeAngle(r->crank);
  double omega = dJointGetHingeAngleRate(r->crank);
  const dReal *P = dBodyGetPosition(r->block_body);
  const dReal *R = dBodyGetRotation(r->block_body);
  const dReal *qb = dBodyGetQuaternion(r->block_body);
  const dReal *vb = dBodyGetLinearVel(r->block_body);
  const dReal *wb = dBodyGetAngularVel(r->block_body);
  double w[3], g[3], wd[3] = {0, 0, 0};
  to_block(R, wb, w);
  dVector3 gw;
  dWorldGetGravity(dBodyGetWorld(r->block_body), gw);
  to_block(R, gw, g);
  double alpha = 0.0;
  if (r->have_last && dt > 0.0) {
    alpha = (omega - r->omega_last) / dt;
    for (int i = 0; i < 3; ++i) wd[i] = (w[i] - r->w_last[i]) / dt;
  }
  r->omega_last = omega;
  memcpy(r->w_last, w, sizeof w);
  r->alpha = alpha;
  double J = 0.0, T = 0.0, Tgas = 0.0, F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  for (int c = 0; c < r->ncyl; ++c) {
    const scReducedCylinder *cy = &r->cyl[c];
    const double *a = cy->geom.axis, *u = cy->geom.bore;
    scSliderCrankPose k;
    sc_slider_crank_eval(&cy->geom, theta, &k);
    if (r->have_last)
      r->gas_work += -r->gas_applied[c] * (k.slide - r->slide[c]);
    r->slide[c] = k.slide;
    r->gas_applied[c] = forces && gas ? gas[c] : 0.0;
    double Ia0[3], Ia[3];
    for (int i = 0; i < 3; ++i)
      Ia0[i] = cy->rod_inertia[3 * i] * a[0] +
               cy->rod_inertia[3 * i + 1] * a[1] +
               cy->rod_inertia[3 * i + 2] * a[2];
    double Iaa = sc_vec3_dot(a, Ia0);
    J += cy->piston_mass * sc_vec3_dot(k.piston_d, k.piston_d) +
         cy->rod_mass * sc_vec3_dot(k.rod_d, k.rod_d) +
         Iaa * k.beta_d * k.beta_d;
    place(cy->piston_body, P, R, qb, k.piston, (double[3]){
          k.piston_d[0] * omega, k.piston_d[1] * omega,
          k.piston_d[2] * omega}, cy->piston_q0, a, 0.0, 0.0, vb, wb);
    place(cy->rod_body, P, R, qb, k.rod, (double[3]){k.rod_d[0] * omega,
          k.rod_d[1] * omega, k.rod_d[2] * omega}, cy->rod_q0, a, k.beta,
          k.beta_d * omega, vb, wb);
    if (!forces) continue;
    double fg = gas ? gas[c] : 0.0;
    // the piston: f = m (g - acc - r' alpha) - F u at its COM
    double dp[3], acc[3], f[3], x[3];
    for (int i = 0; i < 3; ++i) dp[i] = k.piston[i] - cy->geom.piston_com0[i];
    part_acc(k.piston_d, k.piston_dd, dp, omega, w, wd, acc);
    double m = cy->piston_mass;
    for (int i = 0; i < 3; ++i) f[i] = m * (g[i] - acc[i]) - fg * u[i];
    T += sc_vec3_dot(f, k.piston_d);
    Tgas += -fg * sc_vec3_dot(u, k.piston_d);
    for (int i = 0; i < 3; ++i) f[i] -= m * k.piston_d[i] * alpha;
    // the gas force's reaction on the head, on the same line: no wrench
    for (int i = 0; i < 3; ++i) f[i] += fg * u[i];
    sc_vec3_cross(k.piston, f, x);
    for (int i = 0; i < 3; ++i) F[i] += f[i] - m * g[i], M[i] += x[i];
    sc_vec3_cross(cy->geom.piston_com0, g, x);
    for (int i = 0; i < 3; ++i) M[i] -= m * x[i];
    // the con-rod: its COM as the piston's, and its rotation
    double dr[3];
    for (int i = 0; i < 3; ++i) dr[i] = k.rod[i] - cy->geom.rod_com0[i];
    part_acc(k.rod_d, k.rod_dd, dr, omega, w, wd, acc);
    m = cy->rod_mass;
    for (int i = 0; i < 3; ++i) f[i] = m * (g[i] - acc[i]);
    T += sc_vec3_dot(f, k.rod_d);
    for (int i = 0; i < 3; ++i) f[i] -= m * k.rod_d[i] * alpha;
    sc_vec3_cross(k.rod, f, x);
    for (int i = 0; i < 3; ++i) F[i] += f[i] - m * g[i], M[i] += x[i];
    sc_vec3_cross(cy->geom.rod_com0, g, x);
    for (int i = 0; i < 3; ++i) M[i] -= m * x[i];
    // -(I beta_dd_t a + beta_d_t^2 a x I a), I a turned with the rod
    sc_slider_crank_rotate(a, k.beta, Ia0, Ia);
    double bd = k.beta_d * omega, bdd = k.beta_dd * omega * omega;
    double axIa[3];
    sc_vec3_cross(a, Ia, axIa);
    T += -bdd * Iaa * k.beta_d;
    for (int i = 0; i < 3; ++i)
      M[i] += -(Ia[i] * (bdd + k.beta_d * alpha) + bd * bd * axIa[i]);
  }
  // the crank's inertia: its own plus J(theta) about its axis (a crank
  // that is itself a reduced rotor, kinematic in ODE, takes J from
  // r->inertia in the rotors' own solve: src/sim/rotors.c)
  if (!dBodyIsKinematic(r->crank_body)) {
    dMass cm = r->crank_mass;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        cm.I[4 * i + j] += J * r->crank_axis[i] * r->crank_axis[j];
    dBodySetMass(r->crank_body, &cm);
  }
  r->inertia = J;
  r->have_last = forces;
  if (!forces) return;
  r->torque = T;
  r->gas_torque = Tgas;
  const double *a = r->cyl[0].geom.axis;
  double Mb[3], Fw[3], Mw[3], Tw[3];
  for (int i = 0; i < 3; ++i) Mb[i] = M[i] - (T - J * alpha) * a[i];
  to_world(R, F, Fw);
  to_world(R, Mb, Mw);
  to_world(R, a, Tw);
  dBodyAddForce(r->block_body, Fw[0], Fw[1], Fw[2]);
  dBodyAddTorque(r->block_body, Mw[0], Mw[1], Mw[2]);
  dBodyAddTorque(r->crank_body, T * Tw[0], T * Tw[1], T * Tw[2]);
}
