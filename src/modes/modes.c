// Rigid-body modes about the static equilibrium (modes.h, docs/modes.md).
//
// 1. The model settles as for a run (sc_sim_settle). Each SID channel's
//    static deflection x0 gives its damping stiffness k_s(x0); the group
//    of bodies joined to the chosen body, its inertia, the torque roll
//    axis and the mounts' elastic centre are read there.
// 2. Every SID channel becomes a spring on its backbone plus a viscous
//    damper (SC_SID_VISCOUS with k_s fixed at k_s(x0)): c = k_s tg /
//    SC_SID_VISCOUS_OMEGA. The step's Jacobian is taken twice about the
//    settled state (sim_linear.h): A0 with every loss 0, A1 with the
//    model's. The step is linear in the damping forces, so the map with
//    c = k_s tg / omega is exactly A0 + (SC_SID_VISCOUS_OMEGA / omega)
//    (A1 - A0).
// 3. Eigenvalues lambda of the map, mu = ln(lambda) / dt. A constraint's
//    velocity is removed in one step (lambda = 0) and its drift corrected
//    by (1 - ERP) a step: those are far from lambda = 1 and set apart.
//    The undamped modes come from A0; each is then iterated to
//    consistency: omega <- Im(mu) of the eigenvalue that continues it
//    (largest MAC) in A0 + (omega_ref / omega) (A1 - A0).
#include "modes.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/sim_inputs.h"
#include "sidcar/sim_kind.h"
#include "sidcar/sim_linear.h"

#undef I // complex.h's imaginary unit: ODE's dMass has a member I
#define kJ _Complex_I

static const double kPi = 3.14159265358979323846;

// |mu| [1/s] under which an eigenvalue of the model is taken as zero (a
// free mechanism): 0.16 Hz, over the finite differences' noise on a
// double eigenvalue at lambda = 1 (about 0.01 Hz) and under any mount mode.
static const double kZeroRate = 1.0;

scModesOptions sc_modes_default_options(void) {
  scModesOptions o;
  memset(&o, 0, sizeof o);
  o.sim = sc_sim_default_options();
  o.lock_cranks = true;
  o.eps = 1e-6;
  return o;
}

// A SID channel of the model, its parameters as loaded and its static
// deflection.
typedef struct ChannelRef {
  scSidParams *params;
  scSidParams orig;
  double x0; // [m or rad]
} ChannelRef;

typedef struct Work {
  scModel *m;
  const scModesOptions *o;
  ChannelRef *ch;
  int nch;
  double *saved; // the settled state (sc_sim_state_save)
  const bool *in_group;     // per moving body of the settled sim
  int *full_body;           // those bodies (model indices)
  int nfull;
  int n;         // the linear state: 12 x moving bodies + coordinates
} Work;

static bool collect_channels(Work *w, scSim *s, scError *err) {
  scModel *m = w->m;
  int n = m->nsid + 6 * m->nbushing + m->nshaft;
  w->ch = sc_calloc((size_t)(n > 0 ? n : 1), sizeof *w->ch);
  if (!w->ch) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nsid; ++i)
    w->ch[w->nch++] = (ChannelRef){&m->sid[i].params, m->sid[i].params,
                                   sc_sim_axis_sid(s, i)->channel.x};
  for (int i = 0; i < m->nbushing; ++i)
    for (int c = 0; c < 6; ++c)
      w->ch[w->nch++] =
          (ChannelRef){&m->bushing[i].channel[c], m->bushing[i].channel[c],
                       sc_sim_bushing(s, i)->channel[c].x};
  for (int i = 0; i < m->nshaft; ++i)
    w->ch[w->nch++] = (ChannelRef){&m->shaft[i].params, m->shaft[i].params,
                                   sc_sim_shaft(s, i)->channel.x};
  return true;
}

// Every channel as spring + viscous damper, k_s at its static deflection;
// with_loss false: no damping at all.
static void set_viscous(Work *w, bool with_loss) {
  for (int i = 0; i < w->nch; ++i) {
    scSidParams p = w->ch[i].orig;
    p.fixed_ks = sc_sid_damping_stiffness(&w->ch[i].orig, w->ch[i].x0);
    p.stiffness = SC_SID_FIXED;
    p.scheme = SC_SID_VISCOUS;
    if (!with_loss) p.loss = 0.0;
    *w->ch[i].params = p;
  }
}

static void restore_params(Work *w) {
  for (int i = 0; i < w->nch; ++i) *w->ch[i].params = w->ch[i].orig;
}

// Locks what the options ask on a fresh sim.
static bool apply_locks(const Work *w, scSim *s, scError *err) {
  const scModel *m = w->m;
  if (w->o->lock_cranks)
    for (int e = 0; e < m->nengine; ++e)
      if (!sc_sim_lock_joint(s, m->engine[e].crank, err)) return false;
  for (int i = 0; i < w->o->nlock; ++i)
    if (!sc_sim_lock_joint(s, w->o->lock[i], err)) return false;
  return true;
}

// A sim of the model with the scenario's inputs at t = 0 (or NULL, with
// the message: 2, bad input).
static scSim *make_sim(const Work *w, scError *err) {
  scSim *s = sc_sim_create(w->m, &w->o->sim, err);
  if (!s || !w->o->scenario) return s;
  scSimInputs *in = sc_sim_inputs_create(s, w->o->scenario, err);
  if (!in) {
    sc_sim_destroy(s);
    return NULL;
  }
  sc_sim_inputs_apply(in, s, 0.0);
  sc_sim_inputs_free(in);
  return s;
}

// The step's Jacobian about the settled state with the channels as
// set_viscous left them, into *A (allocated here, w->n x w->n: the moving
// bodies' tangents and the kinds' coordinates, sim_linear.h).
static int jacobian(Work *w, double **A, scError *err) {
  scSim *s = make_sim(w, err);
  if (!s) return 2;
  sc_sim_state_restore(s, w->saved);
  sc_sim_hold_engines(s);
  if (w->o->isolate)
    for (int k = 0; k < w->nfull; ++k)
      if (!w->in_group[k]) sc_sim_hold_body(s, w->full_body[k]);
  int rc = 0;
  if (!apply_locks(w, s, err)) rc = 2;
  if (!rc) {
    w->n = sc_sim_linear_size(s);
    *A = malloc(sizeof **A * (size_t)w->n * (size_t)w->n + 1);
    if (!*A) {
      sc_error_set(err, "out of memory");
      rc = 1;
    }
  }
  if (!rc && !sc_sim_step_jacobian(s, w->o->eps, *A, err)) rc = 1;
  sc_sim_destroy(s);
  return rc;
}

// Eigenvalues (mu = ln(lambda) / dt) and right eigenvectors (columns of
// v, complex, n x n column-major) of the row-major map A.
static bool eigen(const double *A, int n, double dt, double complex *mu,
                  double complex *v, scError *err) {
  double *a = malloc(sizeof *a * (size_t)n * (size_t)n);
  double *vr = malloc(sizeof *vr * (size_t)n * (size_t)n);
  double *wr = malloc(sizeof *wr * (size_t)n), *wi = malloc(sizeof *wi * (size_t)n);
  bool ok = a && vr && wr && wi;
  if (ok) {
    memcpy(a, A, sizeof *a * (size_t)n * (size_t)n);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, a, n, wr,
                                    wi, NULL, 1, vr, n);
    if (info != 0) {
      sc_error_set(err, "LAPACK dgeev failed (info %d)", (int)info);
      ok = false;
    }
  } else {
    sc_error_set(err, "out of memory");
  }
  for (int j = 0; ok && j < n; ++j) {
    double complex lambda = wr[j] + kJ * wi[j];
    mu[j] = cabs(lambda) > 0.0 ? clog(lambda) / dt : -INFINITY;
    bool pair = wi[j] != 0.0 && j + 1 < n;
    for (int i = 0; i < n; ++i) {
      double re = vr[(size_t)i * n + j];
      double im = pair ? vr[(size_t)i * n + j + 1] : 0.0;
      v[(size_t)j * n + i] = re + kJ * im;
      if (pair) v[(size_t)(j + 1) * n + i] = re - kJ * im;
    }
    if (pair) {
      lambda = wr[j + 1] + kJ * wi[j + 1];
      mu[j + 1] = clog(lambda) / dt;
      ++j;
    }
  }
  free(a);
  free(vr);
  free(wr);
  free(wi);
  return ok;
}

// The rate [1/s] above which an eigenvalue is the constraints' correction:
// half the ERP's decay rate -ln(1 - erp) / dt.
static double constraint_rate(const scSimOptions *o) {
  double erp = o->erp > 0.0 ? o->erp : 0.2; // ODE's default
  return 0.5 * -log(1.0 - erp) / o->dt;
}

static bool physical(double complex mu, double cut) {
  return isfinite(creal(mu)) && cabs(mu) < cut;
}

static double mac(const double complex *a, const double complex *b, int n) {
  double complex ab = 0.0;
  double aa = 0.0, bb = 0.0;
  for (int i = 0; i < n; ++i) {
    ab += conj(a[i]) * b[i];
    aa += creal(conj(a[i]) * a[i]);
    bb += creal(conj(b[i]) * b[i]);
  }
  return aa > 0.0 && bb > 0.0 ? creal(ab * conj(ab)) / (aa * bb) : 0.0;
}

// The moving index of the body `id`, or -1.
static int moving_index(scSim *s, const scModel *m, dBodyID id) {
  for (int k = 0, b; (b = sc_sim_moving_body(s, k)) >= 0; ++k)
    if (sc_sim_link_body(s, m->body[b].root_link) == id) return k;
  return -1;
}

static void mat3_mul_v(const double R[9], const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

static void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3]) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static double angle_deg(const double a[3], const double b[3]) {
  double c[3];
  cross(a, b, c);
  double ang = atan2(norm3(c), fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]));
  return ang * 180.0 / kPi; // between lines: 0..90
}

// Solves the 3x3 system M x = b (Cramer); false when singular.
static bool solve3(const double M[9], const double b[3], double x[3]) {
  double c0[3] = {M[0], M[3], M[6]}, c1[3] = {M[1], M[4], M[7]},
         c2[3] = {M[2], M[5], M[8]}, t[3];
  cross(c1, c2, t);
  double det = c0[0] * t[0] + c0[1] * t[1] + c0[2] * t[2];
  double scale = norm3(c0) * norm3(c1) * norm3(c2);
  if (!(fabs(det) > 1e-12 * scale)) return false;
  double u[3];
  cross(c1, c2, u);
  x[0] = (b[0] * u[0] + b[1] * u[1] + b[2] * u[2]) / det;
  cross(c2, c0, u);
  x[1] = (b[0] * u[0] + b[1] * u[1] + b[2] * u[2]) / det;
  cross(c0, c1, u);
  x[2] = (b[0] * u[0] + b[1] * u[1] + b[2] * u[2]) / det;
  return true;
}

// The bodies joined to the chosen one through ODE joints (a mechanism
// moves with it when its joints are locked): in_group[k] per moving body;
// their mass, centre of mass and inertia (world axes).
static void group_inertia(scSim *s, const scModel *m, int body, bool *in_group,
                          scModesResult *r) {
  int nm = r->nmoving;
  int *queue = sc_calloc((size_t)nm + 1, sizeof *queue), head = 0, tail = 0;
  dBodyID start = sc_sim_link_body(s, m->body[body].root_link);
  int k0 = moving_index(s, m, start);
  if (!queue || k0 < 0) {
    free(queue);
    return;
  }
  in_group[k0] = true;
  queue[tail++] = k0;
  while (head < tail) {
    dBodyID id = sc_sim_link_body(s, m->body[r->moving_body[queue[head++]]].root_link);
    for (int j = 0; j < dBodyGetNumJoints(id); ++j) {
      dJointID jt = dBodyGetJoint(id, j);
      for (int e = 0; e < 2; ++e) {
        int k = moving_index(s, m, dJointGetBody(jt, e));
        if (k < 0 || in_group[k]) continue;
        in_group[k] = true;
        queue[tail++] = k;
      }
    }
  }
  free(queue);
  r->ngroup = tail;
  double mass = 0.0, mc[3] = {0, 0, 0};
  for (int k = 0; k < nm; ++k) {
    if (!in_group[k]) continue;
    dBodyID id = sc_sim_link_body(s, m->body[r->moving_body[k]].root_link);
    dMass dm;
    dBodyGetMass(id, &dm);
    const dReal *p = dBodyGetPosition(id);
    mass += dm.mass;
    for (int i = 0; i < 3; ++i) mc[i] += dm.mass * p[i];
  }
  r->mass = mass;
  for (int i = 0; i < 3; ++i) r->com[i] = mc[i] / mass;
  memset(r->inertia, 0, sizeof r->inertia);
  for (int k = 0; k < nm; ++k) {
    if (!in_group[k]) continue;
    dBodyID id = sc_sim_link_body(s, m->body[r->moving_body[k]].root_link);
    dMass dm;
    dBodyGetMass(id, &dm);
    const dReal *p = dBodyGetPosition(id), *R = dBodyGetRotation(id);
    double d[3] = {p[0] - r->com[0], p[1] - r->com[1], p[2] - r->com[2]};
    double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double rir = 0.0; // (R I R^T)_ij, ODE's R row-major 3x4
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            rir += R[i * 4 + a] * dm.I[a * 4 + b] * R[j * 4 + b];
        r->inertia[3 * i + j] +=
            rir + dm.mass * ((i == j ? dd : 0.0) - d[i] * d[j]);
      }
  }
  const dReal *R = dBodyGetRotation(start);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r->body_rot[3 * i + j] = R[i * 4 + j];
}

// The torque roll axis I^-1 e_crank of the group.
static void torque_roll_axis(scSim *s, const scModel *m,
                             const scModesOptions *o, scModesResult *r) {
  double e[3];
  if (o->crank_axis_given) {
    mat3_mul_v(r->body_rot, o->crank_axis, e);
  } else if (m->nengine > 0 && sc_sim_joint(s, m->engine[0].crank)) {
    dVector3 a;
    dJointGetHingeAxis(sc_sim_joint(s, m->engine[0].crank), a);
    for (int i = 0; i < 3; ++i) e[i] = a[i];
  } else {
    return;
  }
  double n = norm3(e);
  if (!(n > 0.0)) return;
  for (int i = 0; i < 3; ++i) r->crank_axis[i] = e[i] / n;
  double t[3];
  if (!solve3(r->inertia, r->crank_axis, t)) return;
  n = norm3(t);
  double sign = t[0] * e[0] + t[1] * e[1] + t[2] * e[2] < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < 3; ++i) r->tra[i] = sign * t[i] / n;
  r->tra_angle_deg = angle_deg(r->tra, r->crank_axis);
  r->has_tra = true;
}

// The mounts' stiffness on the group (6x6 about its centre of mass, world
// axes; every bushing with one end in the group, each channel's backbone
// slope at its static deflection), its elastic centre (where the coupling
// block becomes symmetric: Lipkin and Patterson's centre of stiffness)
// and the rotation a static torque about the crank axis gives.
static void elastic_centre(scSim *s, const scModel *m, const bool *in_group,
                           scModesResult *r) {
  double K[36] = {0};
  int mounts = 0;
  for (int i = 0; i < m->nbushing; ++i) {
    const scOdeBushing *b = sc_sim_bushing(s, i);
    int k1 = moving_index(s, m, b->def.body1), k2 = moving_index(s, m, b->def.body2);
    bool g1 = k1 >= 0 && in_group[k1], g2 = k2 >= 0 && in_group[k2];
    if (g1 == g2) continue;
    mounts++;
    // frame 1's axes (world) and frame 2's origin (world)
    double RA[9], qa[4], pB[3];
    const dReal *q1 = b->def.body1 ? dBodyGetQuaternion(b->def.body1) : NULL;
    double qb1[4] = {1, 0, 0, 0};
    if (q1) for (int j = 0; j < 4; ++j) qb1[j] = q1[j];
    sc_quat_mul(qb1, b->def.quat1, qa);
    sc_quat_to_matrix(qa, RA);
    dVector3 p2;
    dBodyGetRelPointPos(b->def.body2, b->def.pos2[0], b->def.pos2[1],
                        b->def.pos2[2], p2);
    double rr[3];
    for (int j = 0; j < 3; ++j) pB[j] = p2[j], rr[j] = pB[j] - r->com[j];
    for (int c = 0; c < 6; ++c) {
      double k;
      sc_curve_eval(&m->bushing[i].channel[c].curve, b->channel[c].x, &k);
      double a[3] = {RA[0 * 3 + c % 3], RA[1 * 3 + c % 3], RA[2 * 3 + c % 3]};
      double J[6] = {0};
      if (c < 3) {
        double ra[3];
        cross(rr, a, ra);
        for (int j = 0; j < 3; ++j) J[j] = a[j], J[3 + j] = ra[j];
      } else {
        for (int j = 0; j < 3; ++j) J[3 + j] = a[j];
      }
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) K[6 * p + q] += k * J[p] * J[q];
    }
  }
  if (mounts == 0) return;
  // K = [[A, B], [B^T, D]]: the centre p (from the COM) makes B + A [p]x
  // symmetric: ((tr A) 1 - A) p = -axial(B - B^T).
  double Am[9], ax[3], tr = K[0] + K[7] + K[14];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Am[3 * i + j] = (i == j ? tr : 0.0) - K[6 * i + j];
  double Bs[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Bs[3 * i + j] = K[6 * i + 3 + j] - K[6 * j + 3 + i];
  ax[0] = -Bs[7], ax[1] = -Bs[2], ax[2] = -Bs[3]; // -(M32, M13, M21)
  double p[3];
  if (!solve3(Am, ax, p)) return;
  for (int i = 0; i < 3; ++i) r->elastic_centre[i] = r->com[i] + p[i];
  const double *e = r->has_tra ? r->crank_axis : NULL;
  if (!e) return;
  double rhs[6] = {0, 0, 0, e[0], e[1], e[2]};
  lapack_int piv[6];
  if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, K, 6, piv, rhs, 1) != 0) return;
  double n = norm3(rhs + 3);
  if (!(n > 0.0)) return;
  for (int i = 0; i < 3; ++i) r->elastic_axis[i] = rhs[3 + i] / n;
  r->elastic_tra_angle_deg = angle_deg(r->elastic_axis, r->tra);
  double d[3];
  cross(p, r->tra, d);
  r->elastic_tra_distance = norm3(d);
  r->has_elastic = true;
}

// Shape and kinetic energy shares of one (undamped) eigenvector v for
// mode md; k0 the chosen body's moving index, rb its centre of mass to the
// group's [m].
static void describe_mode(const scModesResult *r, int k0, const double rb[3],
                          const double complex *v, scMode *md) {
  // the phase and scale that make the body's largest component 1
  const double complex *vb = v + 12 * k0;
  int big = 0;
  for (int i = 1; i < 6; ++i)
    if (cabs(vb[i]) > cabs(vb[big])) big = i;
  double complex z = vb[big];
  for (int k = 0; k < r->nmoving; ++k)
    for (int i = 0; i < 6; ++i)
      md->body_shape[6 * k + i] = creal(v[12 * k + i] / z);
  for (int i = 0; i < 6; ++i) md->shape[i] = md->body_shape[6 * k0 + i];
  // the group's rigid motion at its centre of mass: dp + dth x rb (the
  // velocity is mu times the displacement: the shares are the same)
  double complex uw[6], u[6];
  for (int i = 0; i < 6; ++i) uw[i] = vb[i] / z;
  double complex t[3] = {uw[4] * rb[2] - uw[5] * rb[1],
                         uw[5] * rb[0] - uw[3] * rb[2],
                         uw[3] * rb[1] - uw[4] * rb[0]};
  for (int i = 0; i < 3; ++i) uw[i] += t[i];
  for (int i = 0; i < 3; ++i) { // into the body's axes: R^T
    u[i] = u[3 + i] = 0.0;
    for (int j = 0; j < 3; ++j) {
      u[i] += r->body_rot[3 * j + i] * uw[j];
      u[3 + i] += r->body_rot[3 * j + i] * uw[3 + j];
    }
  }
  double Ib[9]; // the group's inertia in the body's axes: R^T I R
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          sum += r->body_rot[3 * a + i] * r->inertia[3 * a + b] *
                 r->body_rot[3 * b + j];
      Ib[3 * i + j] = sum;
    }
  // share_i = Re(conj(u_i) (M u)_i) / u^H M u: the products of inertia
  // split their energy between the two rotations they couple
  double share[6], total = 0.0;
  for (int i = 0; i < 6; ++i) {
    double complex mu_i = 0.0;
    if (i < 3) mu_i = r->mass * u[i];
    else
      for (int j = 0; j < 3; ++j) mu_i += Ib[3 * (i - 3) + j] * u[3 + j];
    share[i] = creal(conj(u[i]) * mu_i);
    total += share[i];
  }
  for (int i = 0; i < 6; ++i) md->ked[i] = total > 0.0 ? share[i] / total : 0.0;
}

static int cmp_mode(const void *a, const void *b) {
  const scMode *x = a, *y = b;
  return (x->f_undamped > y->f_undamped) - (x->f_undamped < y->f_undamped);
}

// The name of the body that moves most in eigenvector v (for messages).
static const char *most_moving(const scModel *m, const scModesResult *r,
                               const double complex *v) {
  int best = 0;
  double big = -1.0;
  for (int k = 0; k < r->nmoving; ++k)
    for (int i = 0; i < 6; ++i)
      if (cabs(v[12 * k + i]) > big) big = cabs(v[12 * k + i]), best = k;
  return m->link[m->body[r->moving_body[best]].root_link].name;
}

static int analyse(Work *w, const double *A0, const double *D, int k0,
                   const double rb[3],
                   scModesResult *r, scError *err) {
  int n = w->n;
  double dt = w->o->sim.dt, cut = constraint_rate(&w->o->sim);
  double complex *mu = malloc(sizeof *mu * (size_t)n);
  double complex *v = malloc(sizeof *v * (size_t)n * (size_t)n);
  double complex *mu2 = malloc(sizeof *mu2 * (size_t)n);
  double complex *v2 = malloc(sizeof *v2 * (size_t)n * (size_t)n);
  double complex *prev = malloc(sizeof *prev * (size_t)n);
  double *A = malloc(sizeof *A * (size_t)n * (size_t)n);
  r->mode = sc_calloc((size_t)n, sizeof *r->mode);
  int rc = 0;
  if (!mu || !v || !mu2 || !v2 || !prev || !A || !r->mode) {
    sc_error_set(err, "out of memory");
    rc = 1;
  }
  if (!rc && !eigen(A0, n, dt, mu, v, err)) rc = 1;
  for (int j = 0; !rc && j < n; ++j) {
    if (!physical(mu[j], cut)) {
      r->constraint++;
      continue;
    }
    r->physical++;
    const double complex *vj = v + (size_t)j * n;
    if (cabs(mu[j]) < kZeroRate && w->o->free_ok) {
      r->zero++;
      continue;
    }
    if (cabs(mu[j]) < kZeroRate) {
      sc_error_set(err, "a free mechanism: a motion of zero frequency "
                        "(|mu| = %.3g 1/s) moves link '%s' most; lock the "
                        "joint that is free (--lock JOINT) or hold the body",
                   cabs(mu[j]), most_moving(w->m, r, vj));
      rc = 2;
      break;
    }
    if (cimag(mu[j]) == 0.0 && creal(mu[j]) > 0.0) {
      sc_error_set(err, "the equilibrium is unstable: a motion grows at "
                        "%.3g 1/s, link '%s' most", creal(mu[j]),
                   most_moving(w->m, r, vj));
      rc = 1;
      break;
    }
    if (!(cimag(mu[j]) > 0.0)) continue; // the conjugate, or overdamped
    if (w->o->max_hz > 0.0 && cabs(mu[j]) / (2.0 * kPi) > w->o->max_hz) {
      r->above++;
      continue;
    }
    scMode *md = &r->mode[r->nmode++];
    md->body_shape = sc_calloc((size_t)r->nmoving * 6, sizeof *md->body_shape);
    if (!md->body_shape) {
      sc_error_set(err, "out of memory");
      rc = 1;
      break;
    }
    md->f_undamped = cabs(mu[j]) / (2.0 * kPi);
    describe_mode(r, k0, rb, vj, md);
    // consistency: c = k_s tg / omega at the mode's own frequency
    double omega = cabs(mu[j]);
    memcpy(prev, vj, sizeof *prev * (size_t)n);
    double complex now = mu[j];
    for (md->iterations = 1; md->iterations <= 100; ++md->iterations) {
      double scale = SC_SID_VISCOUS_OMEGA / omega;
      for (size_t i = 0; i < (size_t)n * (size_t)n; ++i) A[i] = A0[i] + scale * D[i];
      if (!eigen(A, n, dt, mu2, v2, err)) {
        rc = 1;
        break;
      }
      double best = -1.0;
      int pick = -1;
      for (int q = 0; q < n; ++q) {
        if (!physical(mu2[q], cut) || !(cimag(mu2[q]) > 0.0)) continue;
        double c = mac(prev, v2 + (size_t)q * n, n);
        if (c > best) best = c, pick = q;
      }
      if (pick < 0) {
        sc_error_set(err, "mode at %.4g Hz: no oscillating eigenvalue with "
                          "the SID damping (overdamped?)", md->f_undamped);
        rc = 1;
        break;
      }
      now = mu2[pick];
      memcpy(prev, v2 + (size_t)pick * n, sizeof *prev * (size_t)n);
      double next = cimag(now);
      bool done = fabs(next - omega) <= 1e-12 * omega;
      omega = next;
      if (done) break;
    }
    if (rc) break;
    md->omega_ref = omega;
    md->f_damped = cimag(now) / (2.0 * kPi);
    md->zeta = -creal(now) / cabs(now);
  }
  if (!rc && r->nmode == 0) {
    sc_error_set(err, "no mode: nothing moves (no moving body, or every "
                      "body held)");
    rc = 2;
  }
  if (!rc) qsort(r->mode, (size_t)r->nmode, sizeof *r->mode, cmp_mode);
  free(mu);
  free(v);
  free(mu2);
  free(v2);
  free(prev);
  free(A);
  return rc;
}

// Keeps the settled sim's moving bodies for the holds; with o->isolate
// the modes are of the group alone (every other body held at rest): the
// moving bodies become the group's, *k0 the body's index among them.
static int isolate(Work *w, const scModesOptions *o, scModesResult *r,
                   const bool *in_group, int *k0, scError *err) {
  w->in_group = in_group;
  w->nfull = r->nmoving;
  w->full_body = sc_calloc((size_t)r->nmoving + 1, sizeof *w->full_body);
  if (!w->full_body) {
    sc_error_set(err, "out of memory");
    return 1;
  }
  memcpy(w->full_body, r->moving_body, sizeof *w->full_body * (size_t)r->nmoving);
  if (!o->isolate) return 0;
  int j = 0;
  for (int k = 0; k < r->nmoving; ++k) {
    if (!in_group[k]) continue;
    if (k == *k0) *k0 = j;
    r->moving_body[j] = r->moving_body[k];
    memmove(r->body_com + 3 * j, r->body_com + 3 * k, 3 * sizeof *r->body_com);
    j++;
  }
  r->nmoving = j;
  return 0;
}

int sc_modes_compute(scModel *m, const scModesOptions *o, scModesResult *r,
                     scError *err) {
  memset(r, 0, sizeof *r);
  Work w = {.m = m, .o = o};
  scSim *s = make_sim(&w, err);
  if (!s) return 2;
  int rc = 0;
  bool *in_group = NULL;
  double *A0 = NULL, *A1 = NULL;
  double rb[3] = {0, 0, 0};
  int k0 = -1;
  if (!sc_sim_settle(s, err)) {
    sc_error_prefix(err, "no static equilibrium");
    rc = 1;
  }
  if (!rc) {
    sc_sim_settle_result(s, &r->settle_s, NULL);
    r->nmoving = sc_sim_moving_count(s);
    r->moving_body = sc_calloc((size_t)r->nmoving + 1, sizeof *r->moving_body);
    in_group = sc_calloc((size_t)r->nmoving + 1, sizeof *in_group);
    w.saved = sc_sim_state_save(s);
    if (!r->moving_body || !in_group || !w.saved ||
        !collect_channels(&w, s, err)) {
      sc_error_set(err, "out of memory");
      rc = 1;
    }
  }
  if (!rc) {
    for (int k = 0; k < r->nmoving; ++k) r->moving_body[k] = sc_sim_moving_body(s, k);
    r->nlink = m->nlink;
    r->link_pose = sc_calloc((size_t)m->nlink + 1, sizeof *r->link_pose);
    r->body_com = sc_calloc((size_t)r->nmoving * 3 + 1, sizeof *r->body_com);
    if (!r->link_pose || !r->body_com) {
      sc_error_set(err, "out of memory");
      rc = 1;
    }
  }
  if (!rc) {
    sc_sim_link_poses(s, r->link_pose);
    for (int k = 0; k < r->nmoving; ++k)
      sc_sim_body_motion(s, r->moving_body[k], r->body_com + 3 * k, NULL, NULL);
    dBodyID id = sc_sim_link_body(s, m->body[o->body].root_link);
    k0 = id ? moving_index(s, m, id) : -1;
    if (k0 < 0) {
      sc_error_set(err, "body '%s' does not move (fixed to the world or "
                        "driven): choose a moving body with --body",
                   m->link[m->body[o->body].root_link].name);
      rc = 2;
    }
  }
  if (!rc) {
    group_inertia(s, m, o->body, in_group, r);
    torque_roll_axis(s, m, o, r);
    elastic_centre(s, m, in_group, r);
    const dReal *cb = dBodyGetPosition(sc_sim_link_body(s, m->body[o->body].root_link));
    for (int i = 0; i < 3; ++i) rb[i] = r->com[i] - cb[i];
    if (o->firing_hz > 0.0) r->firing_hz = o->firing_hz;
    else if (m->nengine > 0)
      r->firing_hz = m->engine[0].params.idle_speed / (2.0 * kPi) *
                     m->engine[0].params.ncyl / 2.0; // four-stroke
  }
  sc_sim_destroy(s);
  if (!rc) rc = isolate(&w, o, r, in_group, &k0, err);
  if (!rc) {
    set_viscous(&w, false);
    rc = jacobian(&w, &A0, err);
  }
  if (!rc) {
    set_viscous(&w, true);
    rc = jacobian(&w, &A1, err);
  }
  if (w.ch) restore_params(&w);
  if (!rc) {
    for (size_t i = 0; i < (size_t)w.n * (size_t)w.n; ++i) A1[i] -= A0[i];
    rc = analyse(&w, A0, A1, k0, rb, r, err);
  }
  free(w.ch);
  free(w.full_body);
  free(w.saved);
  free(A0);
  free(A1);
  free(in_group);
  return rc;
}

void sc_modes_result_free(scModesResult *r) {
  if (!r) return;
  for (int i = 0; i < r->nmode; ++i) free(r->mode[i].body_shape);
  free(r->mode);
  free(r->moving_body);
  free(r->link_pose);
  free(r->body_com);
  memset(r, 0, sizeof *r);
}
