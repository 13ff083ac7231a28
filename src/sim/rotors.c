// sidcar:rotors model="reduced" at run time: the rotors that spin about
// axes fixed in one housing (crankshaft, clutch disc, gearbox shafts,
// differential) as a 1-D torsional model of their own, not ODE bodies on
// hinges. docs/driveline.md "Reduced rotors".
//
// Each rotor k turns on its hinge j by the angle q_j relative to its
// parent (the housing or another rotor). Its mass and inertia at q = 0
// are merged into the housing's ODE body (structure.c); its own ODE body
// is kinematic and placed each step where the angles put it, so the
// elements on it (shafts, SID on its hinge, the engine) and the recorder
// and renderer see it as before, and its hinge is a disabled ODE joint
// (angle, rate and dJointAddHingeTorque work; no constraint rows). Every
// step, after all force callbacks:
//   - what the elements put on a rotor's ODE body (force, torque) is moved
//     to the housing, and its moment about each hinge axis carrying the
//     rotor is that hinge's generalised force Q_j;
//   - the rotors' equations, Kane's form with H_k = I_k Omega_k
//     (Omega_k = w + sum over k's chain of qd_i a_i, w the housing's):
//       sum_k in sub(j) a_j . (I_k sum_i qdd_i a_i)
//         = Q_j - sum_k in sub(j) a_j . (I_k (wd + sum_i qd_i ad_i)
//                                        + Omega_k x I_k Omega_k) + G^T l,
//     ad_i = Omega_parent(i) x a_i, wd the housing's angular acceleration
//     of the last step (lagged: the rotors' axial inertia against the
//     housing's is a loop gain of about 0.04 for the car, as the reduced
//     engine's parts), are solved with ODE's semi-implicit Euler and ODE's
//     row laws: the engaged gear meshes (ratio of the rates relative to the
//     mesh's housing; in the backlash gap no row, at a flank a one-sided
//     row with ERP on the phase), the clutches (a row bounded by the
//     capacity), the hinge motors (dParamFMax, e.g. the engine held while
//     the model settles), each with its CFM, as one small LCP;
//   - the housing gets the rest of the angular momentum balance: the
//     elements' torques on the rotors less dH/dt of the rotors beyond what
//     its merged inertia gives: sum_k I_k (qdd + qd ad terms) + Omega_k x
//     I_k Omega_k - w x I_k^m w + (I_k - I_k^m) wd (I_k^m: the merged one,
//     which differs from I_k by a reduced engine's J(theta)).
// After ODE's step the angles advance by dt times the new rates and the
// kinematic bodies are placed on the moved housing.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sidcar/vec3.h"
#include "sim_internal.h"

// A row each mesh, clutch and hinge motor (each at most one a rotor or
// SC_ROTORS_MAX of each: build_meshes and build_grips refuse more).
enum { kMaxRows = 3 * SC_ROTORS_MAX };

typedef struct Rotor {
  int joint;           // model joint
  dJointID hinge;      // the disabled ODE hinge
  dBodyID id;          // the child's kinematic ODE body
  int parent;          // rotor index of the parent, -1: the housing
  unsigned chain;      // bit i: hinge i turns this rotor (itself included)
  const double *added; // a reduced engine's J(theta) on this crank, or NULL
  double axis[3];      // unit axis in the parent ODE body's frame
  double anchor[3];    // a point of it there [m]
  double rest_q[4];    // the child's orientation in the parent's at q = 0
  double rest_p[3];    // and its centre of mass there [m]
  double inertia[9];   // about its COM in its ODE body frame [kg m^2]
  double mass;         // [kg]
  double p0[3];        // its COM in the housing's frame at q = 0, where
                       // the housing's ODE body carries its mass [m]
  double merged[9];    // as merged into the housing, housing axes
  double q, qd;        // angle [rad] and rate [rad/s] on its hinge
  bool orbits;         // its COM is off an axis that turns it
  bool invariant;      // its inertia in the housing's axes does not change
                       // with the angles (axisymmetric about every axis
                       // that turns it): `merged`, else Ih each step
  // this step, in the housing ODE body's frame: orientation, centre of
  // mass, hinge axis and anchor, angular velocity relative to the housing,
  // inertia; and its world COM and angular velocity
  double rq[4], p[3], a[3], A[3], u[3], Ih[9], pw[3], ww[3];
} Rotor;

typedef enum RowKind { ROW_MESH, ROW_CLUTCH, ROW_MOTOR } RowKind;

typedef struct Row {
  RowKind kind;
  int index;                 // gear, clutch or rotor
  double g[SC_ROTORS_MAX];   // d(row rate)/d(qd)
  double target;             // the rate the row wants [rad/s]
  double lo, hi;             // bounds of its force [N m]
  double cfm;                // ODE's constraint force mixing
  double force;              // solved [N m]
} Row;

typedef struct Mesh {        // a sidcar:gear between two of the rotors
  int gear;                  // model gear
  const bool *engaged_now;   // gear.c's engagement
  dJointID joint;            // gear.c's ODE joint (kept disabled)
  double g[SC_ROTORS_MAX];   // d(r2 - ratio r1)/d(qd): the phase rate
  double ref;                // sum g q at the last fresh reference [rad]
  double half_play;          // free for |phase| < this [rad at gear 2]
  double radius2;            // gear 2's pitch radius as gear.c places it
                             // for ODE [m]: ODE's CFM acts on the tooth's
                             // velocity, so on the phase rate as CFM/r2^2
  bool engaged;              // as the last step saw it
  double torque;             // on gear 2 about its axis [N m]
} Mesh;

typedef struct Grip {        // a sidcar:clutch between two of the rotors
  int clutch;                // model clutch
  double g[SC_ROTORS_MAX];   // d(slip)/d(qd)
  int b1, b2;                // its rotors
  scOdeClutch *oc;           // clutch.c's ODE clutch (its motor disabled)
  double axis[3];            // in body 1's ODE frame
  double torque;             // on body 2 about the axis [N m]
} Grip;

typedef struct Train {
  scSim *sim;
  const scRotors *def;
  int housing;               // model body
  dBodyID hb;                // its ODE body
  int n;
  Rotor r[SC_ROTORS_MAX];
  int nmesh, ngrip;
  Mesh mesh[SC_ROTORS_MAX];
  Grip grip[SC_ROTORS_MAX];
  bool settling;             // the meshes without play
  bool have_last;            // w_last valid
  double w_last[3];          // the housing's angular velocity, last apply
                             // (its axes)
  double v_last[3];          // its COM's velocity then (world) [m/s]
  double qdd[SC_ROTORS_MAX]; // solved accelerations [rad/s^2]
  signed char active[kMaxRows]; // the LCP's last active set (warm start)
} Train;

typedef struct Trains {
  Train *t;
  int n;
} Trains;

// --- small dense algebra ---------------------------------------------------

static void mat_vec(const double *M, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = M[3 * i] * v[0] + M[3 * i + 1] * v[1] + M[3 * i + 2] * v[2];
}

// R^T v: a world vector in the frame whose axes are R's columns.
static void to_frame(const double *R, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

// R A R^T for 3x3 row-major
static void rotate_inertia(const double *R, const double *A, double *out) {
  double T[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += R[3 * i + k] * A[3 * k + j];
      T[3 * i + j] = s;
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += T[3 * i + k] * R[3 * j + k];
      out[3 * i + j] = s;
    }
}

static void ode_rotation(dBodyID b, double R[9]) {
  const dReal *r = dBodyGetRotation(b);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[3 * i + j] = r[4 * i + j];
}

// Solves the n x n system A x = b in place (partial pivoting); false if
// singular.
static bool solve_dense(int n, double *A, double *b) {
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int i = c + 1; i < n; ++i)
      if (fabs(A[i * n + c]) > fabs(A[p * n + c])) p = i;
    if (!(fabs(A[p * n + c]) > 1e-300)) return false;
    if (p != c) {
      for (int j = 0; j < n; ++j) {
        double t = A[c * n + j];
        A[c * n + j] = A[p * n + j];
        A[p * n + j] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int i = c + 1; i < n; ++i) {
      double f = A[i * n + c] / A[c * n + c];
      if (f == 0.0) continue;
      for (int j = c; j < n; ++j) A[i * n + j] -= f * A[c * n + j];
      b[i] -= f * b[c];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (int j = i + 1; j < n; ++j) s -= A[i * n + j] * b[j];
    b[i] = s / A[i * n + i];
  }
  return true;
}

// Cholesky factor of the n x n symmetric positive definite M in place
// (lower triangle: L with M = L L^T; its diagonal's inverses in inv);
// false if not positive definite.
static bool cholesky(int n, double *M, double *inv) {
  for (int j = 0; j < n; ++j) {
    double d = M[j * n + j];
    for (int k = 0; k < j; ++k) d -= M[j * n + k] * M[j * n + k];
    if (!(d > 0.0)) return false;
    d = sqrt(d);
    M[j * n + j] = d;
    inv[j] = 1.0 / d;
    for (int i = j + 1; i < n; ++i) {
      double s = M[i * n + j];
      for (int k = 0; k < j; ++k) s -= M[i * n + k] * M[j * n + k];
      M[i * n + j] = s * inv[j];
    }
  }
  return true;
}

// x = L^-1 x with cholesky()'s factor.
static void forward_solve(int n, const double *L, const double *inv,
                          double *x) {
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= L[i * n + k] * x[k];
    x[i] = s * inv[i];
  }
}

// x = M^-1 x with cholesky()'s factor.
static void cholesky_solve(int n, const double *L, const double *inv,
                           double *x) {
  forward_solve(n, L, inv, x);
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= L[k * n + i] * x[k];
    x[i] = s * inv[i];
  }
}

// The bounded LCP of ODE's rows: find P (m) with lo <= P <= hi and
// w = A P - b, w_i = 0 where lo_i < P_i < hi_i, w_i >= 0 at lo, <= 0 at hi,
// by an active set (state -1 at lo, +1 at hi, 0 free) from the last
// step's. A: m x m symmetric positive definite (CFM on its diagonal).
static void solve_lcp(int m, const double *A, const double *b,
                      const double *lo, const double *hi, signed char *st,
                      double *P) {
  for (int i = 0; i < m; ++i)
    if ((st[i] < 0 && !isfinite(lo[i])) || (st[i] > 0 && !isfinite(hi[i])))
      st[i] = 0;
  for (int it = 0; it < 4 * m + 8; ++it) {
    int free_ix[kMaxRows], nf = 0;
    for (int i = 0; i < m; ++i) {
      if (st[i] == 0) free_ix[nf++] = i;
      else P[i] = st[i] < 0 ? lo[i] : hi[i];
    }
    double Af[kMaxRows * kMaxRows], bf[kMaxRows];
    for (int a = 0; a < nf; ++a) {
      int i = free_ix[a];
      bf[a] = b[i];
      for (int j = 0; j < m; ++j)
        if (st[j] != 0) bf[a] -= A[i * m + j] * P[j];
      for (int c = 0; c < nf; ++c) Af[a * nf + c] = A[i * m + free_ix[c]];
    }
    if (nf > 0 && !solve_dense(nf, Af, bf)) return;
    for (int a = 0; a < nf; ++a) P[free_ix[a]] = bf[a];
    // the worst violation changes state, one at a time
    int worst = -1;
    double by = 0.0;
    signed char to = 0;
    for (int i = 0; i < m; ++i) {
      if (st[i] == 0) {
        double v = lo[i] - P[i];
        if (v > by) by = v, worst = i, to = -1;
        v = P[i] - hi[i];
        if (v > by) by = v, worst = i, to = 1;
      } else {
        double w = -b[i];
        for (int j = 0; j < m; ++j) w += A[i * m + j] * P[j];
        double v = st[i] < 0 ? -w : w; // at lo w >= 0, at hi w <= 0
        // scaled to a force like the others: w / A_ii
        v /= A[i * m + i];
        if (v > by) by = v, worst = i, to = 0;
      }
    }
    if (worst < 0 || by <= 1e-12 * (1.0 + fabs(P[worst]))) return;
    st[worst] = to;
  }
}

// --- the train's geometry ----------------------------------------------------

// Places every rotor's ODE body (parents first) where the angles put it on
// the housing as it is now, with its velocities; fills the rotors'
// housing-frame quantities of this step.
static void place_rotors(Train *t) {
  double Rh[9];
  ode_rotation(t->hb, Rh);
  const dReal *Q = dBodyGetQuaternion(t->hb), *P = dBodyGetPosition(t->hb),
              *W = dBodyGetAngularVel(t->hb), *V = dBodyGetLinearVel(t->hb);
  double qh[4] = {Q[0], Q[1], Q[2], Q[3]}, w[3] = {W[0], W[1], W[2]};
  for (int i = 0; i < t->n; ++i) {
    Rotor *r = &t->r[i];
    static const double kOne[4] = {1, 0, 0, 0}, kZero[3] = {0, 0, 0};
    const Rotor *pr = r->parent < 0 ? NULL : &t->r[r->parent];
    const double *pq = pr ? pr->rq : kOne, *pp = pr ? pr->p : kZero,
                 *pu = pr ? pr->u : kZero;
    double Rp[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, an[3], off[3], offr[3],
           pin[3];
    if (pr) sc_quat_to_matrix(pq, Rp);
    mat_vec(Rp, r->axis, r->a);
    mat_vec(Rp, r->anchor, an);
    for (int k = 0; k < 3; ++k) r->A[k] = pp[k] + an[k];
    // turned by q about the axis in the parent's frame
    double h = 0.5 * r->q, sh = sin(h);
    double qr[4] = {cos(h), sh * r->axis[0], sh * r->axis[1], sh * r->axis[2]};
    double rel[4];
    sc_quat_mul(qr, r->rest_q, rel);
    sc_quat_mul(pq, rel, r->rq);
    for (int k = 0; k < 3; ++k) off[k] = r->rest_p[k] - r->anchor[k];
    sc_quat_rotate(qr, off, offr);
    for (int k = 0; k < 3; ++k) pin[k] = r->anchor[k] + offr[k];
    double pq3[3];
    mat_vec(Rp, pin, pq3);
    for (int k = 0; k < 3; ++k) {
      r->p[k] = pp[k] + pq3[k];
      r->u[k] = pu[k] + r->qd * r->a[k];
    }
    if (!r->invariant) {
      double Rr[9];
      sc_quat_to_matrix(r->rq, Rr);
      rotate_inertia(Rr, r->inertia, r->Ih);
    }
    // the world: pose, angular velocity, the COM's velocity
    double q[4], pw[3], uw[3], d[3], c[3], vr[3] = {0, 0, 0}, vw[3];
    sc_quat_mul(qh, r->rq, q);
    dQuaternion dq = {q[0], q[1], q[2], q[3]};
    dBodySetQuaternion(r->id, dq);
    mat_vec(Rh, r->p, pw);
    for (int k = 0; k < 3; ++k) r->pw[k] = P[k] + pw[k];
    dBodySetPosition(r->id, r->pw[0], r->pw[1], r->pw[2]);
    mat_vec(Rh, r->u, uw);
    for (int k = 0; k < 3; ++k) r->ww[k] = w[k] + uw[k];
    dBodySetAngularVel(r->id, r->ww[0], r->ww[1], r->ww[2]);
    for (int j = 0; j < t->n; ++j) {
      if (!(r->chain & (1u << j)) || t->r[j].qd == 0.0) continue;
      for (int k = 0; k < 3; ++k) d[k] = r->p[k] - t->r[j].A[k];
      sc_vec3_cross(t->r[j].a, d, c);
      for (int k = 0; k < 3; ++k) vr[k] += t->r[j].qd * c[k];
    }
    mat_vec(Rh, vr, vw);
    sc_vec3_cross(w, pw, c);
    dBodySetLinearVel(r->id, V[0] + c[0] + vw[0], V[1] + c[1] + vw[1],
                      V[2] + c[2] + vw[2]);
  }
}

// The rates from the ODE hinges (after velocities were set elsewhere:
// sc_sim_roll, sc_sim_spin, a loaded state).
static void read_rates(Train *t) {
  for (int i = 0; i < t->n; ++i) t->r[i].qd = dJointGetHingeAngleRate(t->r[i].hinge);
}

// Rotor index of model body b in the train: -1 the housing, -2 not in it.
static int rotor_of_body(const Train *t, int b) {
  if (b == t->housing) return -1;
  const scModel *m = t->sim->model;
  for (int i = 0; i < t->n; ++i)
    if (m->link[m->joint[t->r[i].joint].child].body == b) return i;
  return -2;
}

// d(a . (Omega_b - Omega_housing))/d(qd) for rotor index k (-1: housing).
static void rate_gradient(const Train *t, int k, const double a[3],
                          double scale, double *g) {
  if (k < 0) return;
  for (int j = 0; j < t->n; ++j)
    if (t->r[k].chain & (1u << j)) g[j] += scale * sc_vec3_dot(a, t->r[j].a);
}

static double phase(const Train *t, const Mesh *me) {
  double s = 0.0;
  for (int j = 0; j < t->n; ++j) s += me->g[j] * t->r[j].q;
  return s - me->ref;
}

static bool build_meshes(Train *t, scError *err) {
  scSim *s = t->sim;
  const scModel *m = s->model;
  for (int g = 0; g < m->ngear; ++g) {
    const scGear *G = &m->gear[g];
    int c1 = rotor_of_body(t, m->link[m->joint[G->joint1].child].body);
    int c2 = rotor_of_body(t, m->link[m->joint[G->joint2].child].body);
    if (c1 < 0 && c2 < 0) continue;
    int h = rotor_of_body(t, scs_gear_housing(s, g));
    if (c1 < 0 || c2 < 0 || h < -1) {
      sc_error_set(err, "%s:%d: gear '%s': one gear is a rotor of the "
                        "reduced sidcar:rotors '%s', the other (or the "
                        "housing) is not: both must be", m->path, G->line,
                   G->name, t->def->name);
      return false;
    }
    if (t->nmesh == SC_ROTORS_MAX) {
      sc_error_set(err, "%s:%d: gear '%s': more than %d gears mesh between "
                        "the rotors of the reduced sidcar:rotors '%s'",
                   m->path, G->line, G->name, SC_ROTORS_MAX, t->def->name);
      return false;
    }
    Mesh *me = &t->mesh[t->nmesh++];
    memset(me, 0, sizeof *me);
    me->gear = g;
    // the joints' axes in the housing's axes (as the rotors')
    double p[3], w1[3], w2[3], a1[3], a2[3], Rh[9];
    scs_joint_line(s, G->joint1, p, w1);
    scs_joint_line(s, G->joint2, p, w2);
    ode_rotation(t->hb, Rh);
    to_frame(Rh, w1, a1);
    to_frame(Rh, w2, a2);
    // r_i = a_i . (Omega_ci - Omega_h): phase rate r2 - ratio r1
    rate_gradient(t, c2, a2, 1.0, me->g);
    rate_gradient(t, h, a2, -1.0, me->g);
    rate_gradient(t, c1, a1, -G->ratio, me->g);
    rate_gradient(t, h, a1, G->ratio, me->g);
    me->half_play = 0.5 * G->backlash;
    // gear.c's placement: parallel axes at distance d, |ratio| = r1 / r2,
    // r2 = d / (1 + |ratio|); bevels on cones of 0.1 m, r2 = L sin(g2)
    double c[3];
    sc_vec3_cross(w1, w2, c);
    if (sqrt(sc_vec3_dot(c, c)) > 1e-9) {
      double s1 = G->ratio > 0 ? -1.0 : 1.0, q = fabs(G->ratio);
      double sigma = acos(fmin(1.0, s1 * sc_vec3_dot(w1, w2)));
      double g1 = atan2(q * sin(sigma), 1.0 + q * cos(sigma));
      me->radius2 = 0.1 * sin(sigma - g1);
    } else {
      double p1[3], p2[3], along = 0.0, dist = 0.0;
      scs_joint_line(s, G->joint1, p1, w1);
      scs_joint_line(s, G->joint2, p2, w2);
      for (int k = 0; k < 3; ++k) along += (p2[k] - p1[k]) * w1[k];
      for (int k = 0; k < 3; ++k) {
        double d = p2[k] - p1[k] - along * w1[k];
        dist += d * d;
      }
      me->radius2 = sqrt(dist) / (1.0 + fabs(G->ratio));
    }
    me->engaged_now = scs_gear_engaged_flag(s, g);
    me->joint = scs_gear_joint(s, g);
    me->engaged = *me->engaged_now;
    me->ref = phase(t, me) + me->ref;
  }
  return true;
}

static bool build_grips(Train *t, scError *err) {
  scSim *s = t->sim;
  const scModel *m = s->model;
  for (int c = 0; c < m->nclutch; ++c) {
    const scClutch *C = &m->clutch[c];
    int b1 = rotor_of_body(t, m->link[m->joint[C->joint1].child].body);
    int b2 = rotor_of_body(t, m->link[m->joint[C->joint2].child].body);
    if (b1 < 0 && b2 < 0) continue;
    if (b1 < 0 || b2 < 0) {
      sc_error_set(err, "%s:%d: clutch '%s': one side is a rotor of the "
                        "reduced sidcar:rotors '%s', the other is not: both "
                        "must be", m->path, C->line, C->name, t->def->name);
      return false;
    }
    if (t->ngrip == SC_ROTORS_MAX) {
      sc_error_set(err, "%s:%d: clutch '%s': more than %d clutches join "
                        "the rotors of the reduced sidcar:rotors '%s'",
                   m->path, C->line, C->name, SC_ROTORS_MAX, t->def->name);
      return false;
    }
    Grip *gr = &t->grip[t->ngrip++];
    memset(gr, 0, sizeof *gr);
    gr->clutch = c;
    gr->b1 = b1;
    gr->b2 = b2;
    scOdeClutch *oc = gr->oc = scs_clutch_ode(s, c);
    for (int k = 0; k < 3; ++k) gr->axis[k] = oc->axis_body1[k];
    dJointDisable(oc->motor);
  }
  return true;
}

// The clutch's axis in the housing's axes (it turns with body 1).
static void grip_gradient(const Train *t, Grip *gr) {
  double a[3];
  sc_quat_rotate(t->r[gr->b1].rq, gr->axis, a);
  memset(gr->g, 0, sizeof gr->g);
  rate_gradient(t, gr->b1, a, 1.0, gr->g);
  rate_gradient(t, gr->b2, a, -1.0, gr->g);
}

// What a reduced rotor cannot carry, refused with the file's line: it is
// a kinematic body placed from its angle, so a joint motor, a contact or a
// brake's motor on it would hold nothing (the multibody model has them).
static bool check_rotor_loads(const scSim *s, const scRotors *d,
                              scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < d->njoint; ++i) {
    const scJoint *J = &m->joint[d->joint[i]];
    int cb = m->link[J->child].body;
    if (!s->joint_id[d->joint[i]]) {
      sc_error_set(err, "%s:%d: sidcar:rotors '%s': joint '%s' is driven "
                        "(sidcar:drive) or not simulated as a hinge; a "
                        "reduced rotor turns freely on its hinge",
                   m->path, d->line, d->name, J->name);
      return false;
    }
    for (int b = 0; b < m->nbrake; ++b)
      if (m->brake[b].joint == d->joint[i]) {
        sc_error_set(err, "%s:%d: brake '%s': on the joint '%s' of the "
                          "reduced sidcar:rotors '%s', where it would "
                          "hold nothing; brake a joint outside it, or make "
                          "it model=\"multibody\"",
                     m->path, m->brake[b].line, m->brake[b].name, J->name,
                     d->name);
        return false;
      }
    for (int g = 0; g < m->ncollision; ++g)
      if (m->link[m->collision[g].link].body == cb) {
        sc_error_set(err, "%s:%d: sidcar:rotors '%s': link '%s' of the "
                          "rotor on '%s' has a collision shape, which a "
                          "reduced rotor cannot carry (no contact holds "
                          "it); remove it, or make it model=\"multibody\"",
                     m->path, d->line, d->name,
                     m->link[m->collision[g].link].name, J->name);
        return false;
      }
  }
  return true;
}

static bool build_train(scSim *s, Train *t, const scRotors *d, scError *err) {
  const scModel *m = s->model;
  if (!check_rotor_loads(s, d, err)) return false;
  t->sim = s;
  t->def = d;
  t->housing = d->housing;
  t->hb = s->body[d->housing];
  t->n = d->njoint;
  double Rh[9];
  ode_rotation(t->hb, Rh);
  for (int i = 0; i < t->n; ++i) {
    Rotor *r = &t->r[i];
    r->joint = d->joint[i];
    r->hinge = s->joint_id[r->joint];
    const scJoint *J = &m->joint[r->joint];
    int cb = m->link[J->child].body, pb = m->link[J->parent].body;
    r->id = s->body[cb];
    r->parent = rotor_of_body(t, pb);
    r->chain = 1u << i;
    if (r->parent >= 0) r->chain |= t->r[r->parent].chain;
    r->added = scs_engine_crank_added_inertia(s, r->joint);
    dBodyID parent = r->parent < 0 ? t->hb : t->r[r->parent].id;
    dVector3 an, ax, v;
    dJointGetHingeAnchor(r->hinge, an);
    dJointGetHingeAxis(r->hinge, ax);
    dBodyGetPosRelPoint(parent, an[0], an[1], an[2], v);
    for (int k = 0; k < 3; ++k) r->anchor[k] = v[k];
    dBodyVectorFromWorld(parent, ax[0], ax[1], ax[2], v);
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k) r->axis[k] = v[k] / n;
    const dReal *cp = dBodyGetPosition(r->id);
    dBodyGetPosRelPoint(parent, cp[0], cp[1], cp[2], v);
    for (int k = 0; k < 3; ++k) r->rest_p[k] = v[k];
    const dReal *qc = dBodyGetQuaternion(r->id), *qp = dBodyGetQuaternion(parent);
    double qcd[4] = {qc[0], qc[1], qc[2], qc[3]};
    double qpc[4] = {qp[0], -qp[1], -qp[2], -qp[3]};
    sc_quat_mul(qpc, qcd, r->rest_q);
    dMass mass;
    dBodyGetMass(r->id, &mass);
    r->mass = mass.mass;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r->inertia[3 * a + b] = mass.I[4 * a + b];
    // its inertia in the housing's axes, as merged (at q = 0)
    double Rc[9], Iw[9];
    ode_rotation(r->id, Rc);
    rotate_inertia(Rc, r->inertia, Iw);
    double RhT[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) RhT[3 * a + b] = Rh[3 * b + a];
    rotate_inertia(RhT, Iw, r->merged);
    // the centre of mass on the axis: else it would orbit the housing,
    // and the merged mass stands still
    double off[3], c[3];
    for (int k = 0; k < 3; ++k) off[k] = r->rest_p[k] - r->anchor[k];
    sc_vec3_cross(off, r->axis, c);
    if (sqrt(sc_vec3_dot(c, c)) > 1e-6) {
      sc_error_set(err, "%s:%d: sidcar:rotors '%s': the centre of mass of "
                        "'%s' is %.3g m off the axis of '%s'; a reduced "
                        "rotor must be balanced on its hinge", m->path,
                   d->line, d->name, m->link[m->body[cb].root_link].name,
                   sqrt(sc_vec3_dot(c, c)), J->name);
      return false;
    }
    r->q = 0.0;
    r->qd = 0.0;
  }
  place_rotors(t); // the housing-frame axes at q = 0
  for (int i = 0; i < t->n; ++i) {
    Rotor *r = &t->r[i];
    // invariant: I^m commutes with the skew matrix of every axis turning
    // it (axisymmetric about each), to round-off of its trace
    const double *I = r->merged;
    double tr = I[0] + I[4] + I[8], worst = 0.0;
    for (int j = 0; j < t->n; ++j) {
      if (!(r->chain & (1u << j))) continue;
      const double *a = t->r[j].a;
      double S[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) {
          double c = 0.0;
          for (int z = 0; z < 3; ++z)
            c += S[3 * x + z] * I[3 * z + y] - I[3 * x + z] * S[3 * z + y];
          worst = fmax(worst, fabs(c));
        }
    }
    r->invariant = worst <= 1e-12 * tr;
    memcpy(r->p0, r->p, sizeof r->p0);
    r->orbits = false;
    for (int j = 0; j < t->n; ++j) {
      if (!(r->chain & (1u << j))) continue;
      double off[3], e[3];
      for (int c = 0; c < 3; ++c) off[c] = r->p[c] - t->r[j].A[c];
      sc_vec3_cross(t->r[j].a, off, e);
      r->orbits = r->orbits || sqrt(sc_vec3_dot(e, e)) > 1e-9;
    }
    if (!r->invariant) memcpy(r->Ih, r->merged, sizeof r->Ih);
  }
  // ODE need not move them in its step (place_rotors does after it):
  // disabled, they are in none of its loops
  for (int i = 0; i < t->n; ++i) dBodyDisable(t->r[i].id);
  return build_meshes(t, err) && build_grips(t, err);
}

// --- the step ------------------------------------------------------------------

// Rotor r's inertia this step in the housing's axes (with a reduced
// engine's J(theta) about the crank axis).
static void rotor_inertia(const Rotor *r, double I[9]) {
  memcpy(I, r->invariant ? r->merged : r->Ih, 9 * sizeof *I);
  if (!r->added) return;
  double J = *r->added;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) I[3 * a + b] += J * r->a[a] * r->a[b];
}

// The rows of this step: meshes (by their engagement and phase), clutches
// (their capacity), hinge motors (their dParamFMax).
static int gather_rows(Train *t, double dt, Row *row) {
  scSim *s = t->sim;
  double erp = dWorldGetERP(s->world), cfm = dWorldGetCFM(s->world);
  int m = 0;
  for (int i = 0; i < t->nmesh; ++i) {
    Mesh *me = &t->mesh[i];
    bool eng = *me->engaged_now;
    dJointDisable(me->joint);
    if (eng && !me->engaged) me->ref += phase(t, me); // fresh: mid-gap
    me->engaged = eng;
    me->torque = 0.0;
    if (!eng) continue;
    double e = phase(t, me), b = t->settling ? 0.0 : me->half_play;
    if (b > 0.0 && fabs(e) <= b) continue; // in the gap
    Row *r = &row[m++];
    r->kind = ROW_MESH;
    r->index = i;
    memcpy(r->g, me->g, sizeof r->g);
    r->cfm = cfm / (me->radius2 * me->radius2);
    if (e > 0.0) {
      r->target = -erp / dt * (e - b);
      // at the flank it pushes the phase back only (ODE's backlash rows)
      r->lo = -HUGE_VAL;
      r->hi = b > 0.0 ? 0.0 : HUGE_VAL;
    } else {
      r->target = -erp / dt * (e + b);
      r->lo = b > 0.0 ? 0.0 : -HUGE_VAL;
      r->hi = HUGE_VAL;
    }
  }
  for (int i = 0; i < t->ngrip; ++i) {
    Grip *gr = &t->grip[i];
    scOdeClutch *oc = gr->oc;
    dJointDisable(oc->motor);
    gr->torque = 0.0;
    double cap = oc->state.capacity;
    if (!(cap > 0.0)) continue;
    Row *r = &row[m++];
    r->kind = ROW_CLUTCH;
    r->index = i;
    grip_gradient(t, gr);
    memcpy(r->g, gr->g, sizeof r->g);
    r->target = 0.0;
    r->lo = -cap;
    r->hi = cap;
    r->cfm = dJointGetAMotorParam(oc->motor, dParamCFM);
  }
  for (int i = 0; i < t->n; ++i) {
    double fmax = dJointGetHingeParam(t->r[i].hinge, dParamFMax);
    if (!(fmax > 0.0)) continue;
    Row *r = &row[m++];
    r->kind = ROW_MOTOR;
    r->index = i;
    memset(r->g, 0, sizeof r->g);
    r->g[i] = 1.0;
    r->target = dJointGetHingeParam(t->r[i].hinge, dParamVel);
    r->lo = -fmax;
    r->hi = fmax;
    r->cfm = dJointGetHingeParam(t->r[i].hinge, dParamCFM);
  }
  return m;
}

static void train_apply(void *element, double dt) {
  Train *t = element;
  int n = t->n;
  // the housing's angular velocity and acceleration in its axes (the
  // rate of its components is that of the vector: w x w = 0)
  double Rh[9];
  ode_rotation(t->hb, Rh);
  const dReal *W = dBodyGetAngularVel(t->hb);
  double Ww[3] = {W[0], W[1], W[2]}, w[3], wd[3] = {0, 0, 0};
  to_frame(Rh, Ww, w);
  const dReal *V = dBodyGetLinearVel(t->hb);
  double Vw[3] = {V[0], V[1], V[2]}, aw[3] = {0, 0, 0}, ah[3], g[3], gw[3];
  if (t->have_last && dt > 0.0)
    for (int k = 0; k < 3; ++k) {
      wd[k] = (w[k] - t->w_last[k]) / dt;
      aw[k] = (Vw[k] - t->v_last[k]) / dt;
    }
  memcpy(t->w_last, w, sizeof w);
  memcpy(t->v_last, Vw, sizeof Vw);
  t->have_last = true;
  to_frame(Rh, aw, ah);
  dVector3 G;
  dWorldGetGravity(t->sim->world, G);
  for (int k = 0; k < 3; ++k) gw[k] = G[k];
  to_frame(Rh, gw, g);
  double ad[SC_ROTORS_MAX][3]; // each axis's rate: Omega_parent x a
  for (int j = 0; j < n; ++j) {
    const Rotor *r = &t->r[j];
    double Wp[3];
    for (int c = 0; c < 3; ++c)
      Wp[c] = w[c] + (r->parent < 0 ? 0.0 : t->r[r->parent].u[c]);
    sc_vec3_cross(Wp, r->a, ad[j]);
  }
  // the elements' forces on the rotors: to the housing, and Q
  double Q[SC_ROTORS_MAX], M[SC_ROTORS_MAX * SC_ROTORS_MAX];
  memset(Q, 0, sizeof(double) * (size_t)n);
  memset(M, 0, sizeof(double) * (size_t)(n * n));
  double F[SC_ROTORS_MAX], Ik[SC_ROTORS_MAX][9], bk[SC_ROTORS_MAX][3];
  double tau_h[3] = {0, 0, 0};
  for (int k = 0; k < n; ++k) {
    Rotor *r = &t->r[k];
    const dReal *f = dBodyGetForce(r->id), *tq = dBodyGetTorque(r->id);
    double fw[3] = {f[0], f[1], f[2]}, tw[3] = {tq[0], tq[1], tq[2]};
    double fk[3] = {0, 0, 0}, tk[3];
    bool force = fw[0] != 0.0 || fw[1] != 0.0 || fw[2] != 0.0;
    if (force) {
      dBodyAddForceAtPos(t->hb, fw[0], fw[1], fw[2], r->pw[0], r->pw[1],
                         r->pw[2]);
      dBodySetForce(r->id, 0, 0, 0);
      to_frame(Rh, fw, fk);
    }
    to_frame(Rh, tw, tk);
    for (int c = 0; c < 3; ++c) tau_h[c] += tk[c];
    dBodySetTorque(r->id, 0, 0, 0);
    for (int j = 0; j < n; ++j) {
      if (!(r->chain & (1u << j))) continue;
      Q[j] += sc_vec3_dot(t->r[j].a, tk);
      if (!force) continue;
      double d[3], mf[3];
      for (int c = 0; c < 3; ++c) d[c] = r->p[c] - t->r[j].A[c];
      sc_vec3_cross(d, fk, mf);
      Q[j] += sc_vec3_dot(t->r[j].a, mf);
    }
    // a COM off an axis that turns it (the spider on the carrier): its
    // translation, e_j = a_j x (p - A_j) per qd_j, in M, and the weight
    // and the housing's acceleration at it (lagged) in Q: m e_j . (g - a_p)
    if (r->orbits) {
      double e[SC_ROTORS_MAX][3], ap[3], c1[3], c2[3], c3[3];
      sc_vec3_cross(wd, r->p, c1);
      sc_vec3_cross(w, r->p, c2);
      sc_vec3_cross(w, c2, c3);
      for (int c = 0; c < 3; ++c) ap[c] = g[c] - (ah[c] + c1[c] + c3[c]);
      for (int j = 0; j < n; ++j) {
        if (!(r->chain & (1u << j))) continue;
        double d[3];
        for (int c = 0; c < 3; ++c) d[c] = r->p[c] - t->r[j].A[c];
        sc_vec3_cross(t->r[j].a, d, e[j]);
        Q[j] += r->mass * sc_vec3_dot(e[j], ap);
      }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if ((r->chain & (1u << i)) && (r->chain & (1u << j)))
            M[j * n + i] += r->mass * sc_vec3_dot(e[i], e[j]);
    }
    // inertia and the velocity terms: b_k = I (wd + sum qd ad) + W x I W
    rotor_inertia(r, Ik[k]);
    double acc[3] = {wd[0], wd[1], wd[2]}, Om[3], IW[3], WIW[3], Ia[3];
    for (int j = 0; j < n; ++j)
      if (r->chain & (1u << j))
        for (int c = 0; c < 3; ++c) acc[c] += t->r[j].qd * ad[j][c];
    for (int c = 0; c < 3; ++c) Om[c] = w[c] + r->u[c];
    mat_vec(Ik[k], acc, bk[k]);
    mat_vec(Ik[k], Om, IW);
    sc_vec3_cross(Om, IW, WIW);
    for (int c = 0; c < 3; ++c) bk[k][c] += WIW[c];
    for (int i = 0; i < n; ++i) {
      if (!(r->chain & (1u << i))) continue;
      mat_vec(Ik[k], t->r[i].a, Ia);
      for (int j = 0; j < n; ++j)
        if (r->chain & (1u << j))
          M[j * n + i] += sc_vec3_dot(t->r[j].a, Ia);
    }
  }
  for (int j = 0; j < n; ++j) {
    F[j] = Q[j];
    for (int k = 0; k < n; ++k)
      if (t->r[k].chain & (1u << j)) F[j] -= sc_vec3_dot(t->r[j].a, bk[k]);
  }
  // semi-implicit Euler with the rows: qd+ = qd + dt M^-1 (F + G^T l)
  Row row[kMaxRows];
  int m = gather_rows(t, dt, row);
  // with M = L L^T: z = L^-1 F, Z_a = L^-1 g_a, so g_a M^-1 g_c = Z_a . Z_c
  // and g_a M^-1 F = Z_a . z; one full solve for qdd at the end
  double z[SC_ROTORS_MAX], inv[SC_ROTORS_MAX];
  // positive definite: every rotor's inertia is (ODE's dMassCheck)
  if (!cholesky(n, M, inv)) return;
  memcpy(z, F, sizeof(double) * (size_t)n);
  forward_solve(n, M, inv, z);
  double Z[kMaxRows][SC_ROTORS_MAX];
  for (int a = 0; a < m; ++a) {
    memcpy(Z[a], row[a].g, sizeof(double) * (size_t)n);
    forward_solve(n, M, inv, Z[a]);
  }
  double rhs[SC_ROTORS_MAX];
  memcpy(rhs, F, sizeof(double) * (size_t)n);
  if (m > 0) {
    double A[kMaxRows * kMaxRows], b[kMaxRows], lo[kMaxRows], hi[kMaxRows],
        P[kMaxRows];
    for (int a = 0; a < m; ++a) {
      double gv = 0.0, gz = 0.0;
      for (int j = 0; j < n; ++j) {
        gv += row[a].g[j] * t->r[j].qd;
        gz += Z[a][j] * z[j];
      }
      b[a] = row[a].target - gv - dt * gz;
      for (int c = 0; c <= a; ++c) {
        double sum = 0.0;
        for (int j = 0; j < n; ++j) sum += Z[a][j] * Z[c][j];
        A[a * m + c] = A[c * m + a] = sum; // for the impulse P = dt l
      }
      A[a * m + a] += row[a].cfm / dt;
      lo[a] = row[a].lo * dt;
      hi[a] = row[a].hi * dt;
      P[a] = 0.0;
    }
    solve_lcp(m, A, b, lo, hi, t->active, P);
    for (int a = 0; a < m; ++a) {
      row[a].force = P[a] / dt;
      for (int j = 0; j < n; ++j) rhs[j] += row[a].force * row[a].g[j];
      if (row[a].kind == ROW_MESH) t->mesh[row[a].index].torque = row[a].force;
      if (row[a].kind == ROW_CLUTCH)
        t->grip[row[a].index].torque = -row[a].force;
    }
  }
  double qdd[SC_ROTORS_MAX];
  memcpy(qdd, rhs, sizeof(double) * (size_t)n);
  cholesky_solve(n, M, inv, qdd); // M^-1 (F + G^T l)
  memcpy(t->qdd, qdd, sizeof(double) * (size_t)n);
  // the housing: the rotors' torques less their dH/dt beyond its own
  for (int k = 0; k < n; ++k) {
    const Rotor *r = &t->r[k];
    double acc[3] = {0, 0, 0}, h[3], IMw[3], wIw[3], Imwd[3];
    for (int j = 0; j < n; ++j)
      if (r->chain & (1u << j))
        for (int c = 0; c < 3; ++c) acc[c] += qdd[j] * t->r[j].a[c];
    mat_vec(Ik[k], acc, h);
    mat_vec(r->merged, w, IMw);
    sc_vec3_cross(w, IMw, wIw);
    mat_vec(r->merged, wd, Imwd);
    // bk holds I (wd + ...) + W x I W: less I^m wd and w x I^m w
    for (int c = 0; c < 3; ++c)
      tau_h[c] -= h[c] + bk[k][c] - Imwd[c] - wIw[c];
    if (!r->orbits) continue;
    // its weight where it is, not at p0; the reaction of its relative
    // acceleration, -m sum e_j qdd_j at p
    double f[3] = {0, 0, 0}, dp[3], mg[3], x[3], fw[3], pw[3];
    for (int j = 0; j < n; ++j) {
      if (!(r->chain & (1u << j))) continue;
      double d[3], e[3];
      for (int c = 0; c < 3; ++c) d[c] = r->p[c] - t->r[j].A[c];
      sc_vec3_cross(t->r[j].a, d, e);
      for (int c = 0; c < 3; ++c) f[c] -= r->mass * e[c] * qdd[j];
    }
    for (int c = 0; c < 3; ++c) {
      dp[c] = r->p[c] - r->p0[c];
      mg[c] = r->mass * g[c];
    }
    sc_vec3_cross(dp, mg, x);
    for (int c = 0; c < 3; ++c) tau_h[c] += x[c];
    mat_vec(Rh, f, fw);
    mat_vec(Rh, r->p, pw);
    const dReal *P = dBodyGetPosition(t->hb);
    dBodyAddForceAtPos(t->hb, fw[0], fw[1], fw[2], P[0] + pw[0], P[1] + pw[1],
                       P[2] + pw[2]);
  }
  double tw[3];
  mat_vec(Rh, tau_h, tw);
  dBodyAddTorque(t->hb, tw[0], tw[1], tw[2]);
}

// After ODE's step: the angles advance with the new rates (semi-implicit
// Euler, as ODE's), and the rotors go where the moved housing puts them;
// the clutches' and meshes' recorded states.
static void train_after(Train *t, double dt) {
  scSim *s = t->sim;
  double slip_begin[SC_ROTORS_MAX];
  for (int i = 0; i < t->ngrip; ++i)
    slip_begin[i] = t->grip[i].oc->slip_begin;
  for (int i = 0; i < t->n; ++i) {
    Rotor *r = &t->r[i];
    r->qd += dt * t->qdd[i];
    double d = dBodyGetAngularDamping(r->id);
    if (d > 0.0) {
      double thr = dBodyGetAngularDampingThreshold(r->id);
      if (sc_vec3_dot(r->ww, r->ww) > thr * thr) r->qd *= 1.0 - d;
    }
    r->q += dt * r->qd;
  }
  place_rotors(t);
  for (int i = 0; i < t->nmesh; ++i)
    scs_gear_set_torque(s, t->mesh[i].gear, t->mesh[i].torque);
  for (int i = 0; i < t->ngrip; ++i) {
    Grip *gr = &t->grip[i];
    scOdeClutch *oc = gr->oc;
    scClutchState *st = &oc->state;
    sc_ode_clutch_rates(oc, &st->w1, &st->w2);
    st->slip = st->w1 - st->w2;
    st->torque = gr->torque;
    st->dissipated += st->torque * 0.5 * (slip_begin[i] + st->slip) * dt;
    st->locked = fabs(st->slip) <= oc->lock_speed ? 1.0 : 0.0;
  }
}

// --- the kind --------------------------------------------------------------------

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  Trains *k = sc_calloc(1, sizeof *k);
  *data = k;
  int n = 0;
  for (int i = 0; i < m->nrotors; ++i) n += m->rotors[i].reduced;
  if (k && n > 0) k->t = sc_calloc((size_t)n, sizeof *k->t);
  if (!k || (n > 0 && !k->t)) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nrotors; ++i) {
    if (!m->rotors[i].reduced) continue;
    Train *t = &k->t[k->n++];
    if (!build_train(s, t, &m->rotors[i], err) ||
        !sc_sim_add_force(s, m->rotors[i].name, train_apply, t, NULL, 0, NULL,
                          NULL, err))
      return false;
  }
  return true;
}

static void after(scSim *s, void *data) {
  Trains *k = data;
  for (int i = 0; i < k->n; ++i) train_after(&k->t[i], s->opt.dt);
}

// The meshes settle without play, then take a fresh reference (mid-gap),
// as gear.c does with ODE's.
static void settle(scSim *s, void *data, bool begin) {
  (void)s;
  Trains *k = data;
  for (int i = 0; i < k->n; ++i) {
    Train *t = &k->t[i];
    t->settling = begin;
    if (begin) continue;
    for (int g = 0; g < t->nmesh; ++g) t->mesh[g].ref += phase(t, &t->mesh[g]);
  }
}

// At rest after the settle, as sim.c leaves every body: no rates.
static void settled(scSim *s, void *data) {
  (void)s;
  Trains *k = data;
  for (int i = 0; i < k->n; ++i) {
    Train *t = &k->t[i];
    for (int j = 0; j < t->n; ++j) t->r[j].qd = 0.0;
    memset(t->qdd, 0, sizeof t->qdd);
    place_rotors(t);
    t->have_last = false;
  }
}

// Velocities were set (sc_sim_spin, sc_sim_roll): the rates from the
// hinges, the housing's acceleration history anew.
static void restart(scSim *s, void *data) {
  (void)s;
  Trains *k = data;
  for (int i = 0; i < k->n; ++i) {
    read_rates(&k->t[i]);
    place_rotors(&k->t[i]);
    k->t[i].have_last = false;
  }
}

static void destroy(scSim *s, void *data) {
  (void)s;
  Trains *k = data;
  if (!k) return;
  free(k->t);
  free(k);
}

// The run state (sidcar/sim_state.h): angles, rates, the meshes'
// references and engagement, the housing's last rate, the active set.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  (void)s;
  Trains *k = data;
  for (int i = 0; i < k->n; ++i) {
    const Train *t = &k->t[i];
    for (int j = 0; j < t->n; ++j) {
      SC_STATE_PUT(w, t->r[j].q);
      SC_STATE_PUT(w, t->r[j].qd);
    }
    for (int g = 0; g < t->nmesh; ++g) {
      SC_STATE_PUT(w, t->mesh[g].ref);
      SC_STATE_PUT(w, t->mesh[g].engaged);
      SC_STATE_PUT(w, t->mesh[g].torque);
    }
    for (int g = 0; g < t->ngrip; ++g) SC_STATE_PUT(w, t->grip[g].torque);
    SC_STATE_PUT(w, t->settling);
    SC_STATE_PUT(w, t->have_last);
    SC_STATE_PUT(w, t->w_last);
    SC_STATE_PUT(w, t->v_last);
    SC_STATE_PUT(w, t->qdd);
    SC_STATE_PUT(w, t->active);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  (void)s;
  Trains *k = data;
  bool ok = true;
  for (int i = 0; i < k->n; ++i) {
    Train *t = &k->t[i];
    for (int j = 0; j < t->n; ++j)
      ok = ok && SC_STATE_GET(r, t->r[j].q) && SC_STATE_GET(r, t->r[j].qd);
    for (int g = 0; g < t->nmesh; ++g)
      ok = ok && SC_STATE_GET(r, t->mesh[g].ref) &&
           SC_STATE_GET(r, t->mesh[g].engaged) &&
           SC_STATE_GET(r, t->mesh[g].torque);
    for (int g = 0; g < t->ngrip; ++g)
      ok = ok && SC_STATE_GET(r, t->grip[g].torque);
    ok = ok && SC_STATE_GET(r, t->settling) && SC_STATE_GET(r, t->have_last) &&
         SC_STATE_GET(r, t->w_last) && SC_STATE_GET(r, t->v_last) &&
         SC_STATE_GET(r, t->qdd) &&
         SC_STATE_GET(r, t->active);
    if (ok) place_rotors(t);
  }
  return ok;
}

const scSimKind sc_kind_rotors = {.name = "rotors", .build = build,
                                  .after = after, .settle = settle,
                                  .settled = settled, .restart = restart,
                                  .destroy = destroy,
    .save = save_state, .load = load_state};
