// sc_sim_roll: start a vehicle rolling. Every moving body gets the
// vehicle's velocity along the road, plus what its tree joints' relative
// rates add. The rates satisfy, as velocity constraints, every tire
// rolling without slip at its contact point, every loop joint, every
// engaged gear mesh and clutch, every half-shaft without twist rate, and
// every joint with a spring or damper on it (sidcar:sid, sidcar:damper)
// at rate 0: steady rolling deflects nothing. Of the rates that do, the
// smallest are taken, in a norm that weighs the driveline's joints (the
// wheel hubs, the gears', clutches' and engines' hinges) 1e6 times less
// than the rest: where a wheel could also turn by its suspension arm's
// rotation, the hub turns. So the wheels roll, the driveline turns through
// the differential and an engaged gear and clutch up to the crank, and what
// no constraint moves (a gearbox input in neutral) stays at rest on its
// housing. Deflections and SID states are untouched.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sidcar/scenario.h"
#include "sidcar/vec3.h"
#include "sim_internal.h"

// A velocity constraint is linear in the bodies' screws (w, v0: angular
// velocity and the velocity of the point at the world origin), and so in
// the joint rates q: row . q = rhs.
typedef struct System {
  int n;         // unknowns: tree hinges and sliders
  int m, cap;    // rows
  double *a;     // m x n
  double *rhs;   // m
  const char **what; // m: the element a row is for, for messages
} System;

// A body's screw as base + T q: T is 6 x n (w rows 0-2, v0 rows 3-5).
typedef struct Roll {
  const scSim *s;
  int nbody;
  double *t;     // nbody x 6 x n
  bool *set;     // nbody
  double base[3]; // every body's v0 without the joint rates [m/s]
  System sys;
} Roll;

static double *screw_of(Roll *r, int b) { return r->t + (size_t)b * 6 * r->sys.n; }

// A new row, zeroed; NULL when out of memory.
static double *new_row(Roll *r, const char *what, double rhs) {
  System *y = &r->sys;
  if (y->m == y->cap) {
    int cap = y->cap ? 2 * y->cap : 64;
    double *a = realloc(y->a, (size_t)cap * (size_t)y->n * sizeof *a);
    if (a) y->a = a;
    double *b = realloc(y->rhs, (size_t)cap * sizeof *b);
    if (b) y->rhs = b;
    const char **w = realloc(y->what, (size_t)cap * sizeof *w);
    if (w) y->what = w;
    if (!a || !b || !w) return NULL;
    y->cap = cap;
  }
  double *row = y->a + (size_t)y->m * (size_t)y->n;
  memset(row, 0, (size_t)y->n * sizeof *row);
  y->rhs[y->m] = rhs;
  y->what[y->m++] = what;
  return row;
}

// Adds to `row` the term cw . w_b + cv . v0_b of body b (none for the
// world), its base part moved to the right-hand side.
static void add_term(Roll *r, double *row, int b, const double cw[3],
                     const double cv[3]) {
  if (b < 0 || !r->s->body[b]) return;
  const double *t = screw_of(r, b);
  int n = r->sys.n;
  for (int c = 0; c < n; ++c) {
    double v = 0.0;
    for (int k = 0; k < 3; ++k)
      v += cw[k] * t[k * n + c] + cv[k] * t[(3 + k) * n + c];
    row[c] += v;
  }
  r->sys.rhs[r->sys.m - 1] -= sc_vec3_dot(cv, r->base);
}

static const double kZero[3] = {0, 0, 0};

// Rows: (w_b1 - w_b2) . u = 0.
static bool angular_row(Roll *r, const char *what, int b1, int b2,
                        const double u[3]) {
  double *row = new_row(r, what, 0.0);
  if (!row) return false;
  double u2[3] = {-u[0], -u[1], -u[2]};
  add_term(r, row, b1, u, kZero);
  add_term(r, row, b2, u2, kZero);
  return true;
}

// Rows: (velocity of point p on b1 - on b2) . u = 0. On a body the point
// velocity is v0 + w x p, so its u component is u . v0 + (p x u) . w.
static bool point_row(Roll *r, const char *what, int b1, int b2,
                      const double p[3], const double u[3]) {
  double *row = new_row(r, what, 0.0);
  if (!row) return false;
  double pu[3], npu[3], nu[3] = {-u[0], -u[1], -u[2]};
  sc_vec3_cross(p, u, pu);
  for (int k = 0; k < 3; ++k) npu[k] = -pu[k];
  add_term(r, row, b1, pu, u);
  add_term(r, row, b2, npu, nu);
  return true;
}

// Two unit vectors normal to unit a.
static void normals(const double a[3], double e1[3], double e2[3]) {
  double t[3] = {1, 0, 0};
  if (fabs(a[0]) > 0.6) t[0] = 0, t[1] = 1;
  sc_vec3_cross(a, t, e1);
  sc_vec3_unit(e1);
  sc_vec3_cross(a, e1, e2);
}

static int body_of_link(const scModel *m, int l) {
  return l < 0 ? -1 : m->link[l].body;
}

static bool loop_rows(Roll *r, const scLoopJoint *lp) {
  const scModel *m = r->s->model;
  scPose base = lp->link1 < 0 ? sc_pose_identity()
                              : scs_link_world(r->s, lp->link1);
  scPose fw = sc_pose_mul(&base, &lp->frame1);
  double axis[3], e1[3], e2[3];
  sc_quat_rotate(fw.q, lp->axis, axis);
  normals(axis, e1, e2);
  int b1 = body_of_link(m, lp->link1), b2 = body_of_link(m, lp->link2);
  // A loop on a kinematic body is no ODE joint (the reduced engine's
  // piston pins: its parts are placed, not simulated).
  for (int k = 0; k < 2; ++k) {
    int b = k ? b2 : b1;
    if (b >= 0 && r->s->body[b] && dBodyIsKinematic(r->s->body[b])) return true;
  }
  static const double ex[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double *en[2] = {e1, e2};
  bool ok = true;
  switch (lp->type) {
  case SC_LOOP_SPHERICAL:
  case SC_LOOP_REVOLUTE:
    for (int k = 0; k < 3; ++k)
      ok = ok && point_row(r, lp->name, b1, b2, fw.p, ex[k]);
    for (int k = 0; lp->type == SC_LOOP_REVOLUTE && k < 2; ++k)
      ok = ok && angular_row(r, lp->name, b1, b2, en[k]);
    break;
  case SC_LOOP_PRISMATIC:
  case SC_LOOP_FIXED:
    for (int k = 0; k < 3; ++k)
      ok = ok && angular_row(r, lp->name, b1, b2, ex[k]);
    for (int k = 0; k < 2; ++k)
      ok = ok && point_row(r, lp->name, b1, b2, fw.p, en[k]);
    if (lp->type == SC_LOOP_FIXED)
      ok = ok && point_row(r, lp->name, b1, b2, fw.p, axis);
    break;
  }
  return ok;
}

// Every body's T, from the root down the tree: a child's screw is its
// parent's plus its joint's unit screw times its rate.
static void propagate(Roll *r, const int *column) {
  const scSim *s = r->s;
  const scModel *m = s->model;
  int n = r->sys.n;
  r->set[m->link[0].body] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int j = 0; j < m->njoint; ++j) {
      int pb = m->link[m->joint[j].parent].body;
      int cb = m->link[m->joint[j].child].body;
      if (!r->set[pb] || r->set[cb]) continue;
      double *tc = screw_of(r, cb);
      memcpy(tc, screw_of(r, pb), 6 * (size_t)n * sizeof *tc);
      if (column[j] >= 0) {
        double p[3], a[3];
        scs_joint_line(s, j, p, a);
        int c = column[j];
        if (dJointGetType(s->joint_id[j]) == dJointTypeHinge) {
          double pa[3]; // a rotation about the line: w = a, v0 = p x a
          sc_vec3_cross(p, a, pa);
          for (int k = 0; k < 3; ++k) {
            tc[k * n + c] += a[k];
            tc[(3 + k) * n + c] += pa[k];
          }
        } else {
          for (int k = 0; k < 3; ++k) tc[(3 + k) * n + c] += a[k];
        }
      }
      r->set[cb] = grew = true;
    }
  }
}

// The smallest |q / scale| with A q = rhs: A's columns are scaled, the
// independent rows kept by modified Gram-Schmidt on the normalised rows
// (dependent ones are checked by the residual afterwards), then q is
// scaled back. q has n entries; false when out of memory.
static bool min_norm_solve(System *y, const double *scale, double *q) {
  int n = y->n, m = y->m;
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < n; ++c) y->a[(size_t)i * (size_t)n + c] *= scale[c];
  double *u = sc_calloc((size_t)m * (size_t)n + 1, sizeof *u); // basis rows
  double *z = sc_calloc((size_t)m + 1, sizeof *z); // q's coordinates in u
  double *row = sc_calloc((size_t)n + 1, sizeof *row);
  if (!u || !z || !row) {
    free(u), free(z), free(row);
    return false;
  }
  int kept = 0;
  for (int i = 0; i < m; ++i) {
    const double *ai = y->a + (size_t)i * (size_t)n;
    double norm = 0.0;
    for (int c = 0; c < n; ++c) norm += ai[c] * ai[c];
    norm = sqrt(norm);
    if (!(norm > 0.0)) continue;
    for (int c = 0; c < n; ++c) row[c] = ai[c] / norm;
    double rhs = y->rhs[i] / norm;
    for (int pass = 0; pass < 2; ++pass) // twice: orthogonal to rounding
      for (int k = 0; k < kept; ++k) {
        const double *uk = u + (size_t)k * (size_t)n;
        double d = 0.0;
        for (int c = 0; c < n; ++c) d += row[c] * uk[c];
        for (int c = 0; c < n; ++c) row[c] -= d * uk[c];
        rhs -= d * z[k];
      }
    double left = 0.0;
    for (int c = 0; c < n; ++c) left += row[c] * row[c];
    left = sqrt(left);
    if (left < 1e-9) continue; // dependent on the rows before
    double *uk = u + (size_t)kept * (size_t)n;
    for (int c = 0; c < n; ++c) uk[c] = row[c] / left;
    z[kept++] = rhs / left;
  }
  memset(q, 0, (size_t)n * sizeof *q);
  for (int k = 0; k < kept; ++k)
    for (int c = 0; c < n; ++c) q[c] += z[k] * u[(size_t)k * (size_t)n + c];
  for (int c = 0; c < n; ++c) q[c] *= scale[c];
  for (int i = 0; i < m; ++i) // A as it was, for the residual
    for (int c = 0; c < n; ++c) y->a[(size_t)i * (size_t)n + c] /= scale[c];
  free(u), free(z), free(row);
  return true;
}

// Where the vehicle rolls: its own x axis (the vehicle probes' forward,
// vehicle.c) in the road's plane, whose normal is the mean of the loaded
// tires'; false when no tire touches.
static bool road_direction(const scSim *s, double forward[3]) {
  const scModel *m = s->model;
  double nsum[3] = {0, 0, 0};
  bool any = false;
  for (int i = 0; i < m->ntire; ++i) {
    double p[3], l[3], nt[3];
    if (!scs_tire_contact(s, i, p, l, nt)) continue;
    for (int k = 0; k < 3; ++k) nsum[k] += nt[k];
    any = true;
  }
  if (!any || !sc_vec3_unit(nsum)) return false;
  const dReal *R = dBodyGetRotation(s->body[m->link[0].body]);
  double x[3] = {R[0], R[4], R[8]};
  double xn = sc_vec3_dot(x, nsum);
  for (int k = 0; k < 3; ++k) forward[k] = x[k] - xn * nsum[k];
  return sc_vec3_unit(forward);
}

bool sc_sim_roll_check(const scSim *s, scError *err) {
  const scModel *m = s->model;
  if (sc_model_root_is_world(m) || m->ntire == 0 || m->nlink == 0 ||
      !s->body[m->link[0].body]) {
    sc_error_set(err, "the model has no vehicle to roll (a free root link "
                      "with sidcar:tire wheels)");
    return false;
  }
  if (m->ndrive > 0) {
    sc_error_set(err, "joint '%s' is driven (sidcar:drive): a driven model "
                      "cannot be set rolling",
                 m->joint[m->drive[0].joint].name);
    return false;
  }
  return true;
}

// A point given in a frame, in the world.
static void point_world(const scPose *f, const double p[3], double out[3]) {
  sc_quat_rotate(f->q, p, out);
  for (int k = 0; k < 3; ++k) out[k] += f->p[k];
}

// The largest |A q - rhs| row, relative to the speed's scale.
static int worst_row(const System *y, const double *q, double *worst) {
  int at = -1;
  *worst = 0.0;
  for (int i = 0; i < y->m; ++i) {
    const double *ai = y->a + (size_t)i * (size_t)y->n;
    double res = -y->rhs[i], norm = 0.0;
    for (int c = 0; c < y->n; ++c) res += ai[c] * q[c], norm += ai[c] * ai[c];
    res = norm > 0.0 ? fabs(res) / sqrt(norm) : fabs(res);
    if (res > *worst) *worst = res, at = i;
  }
  return at;
}

// Rows: rate 0 on every joint a spring or damper acts on.
static bool held_rows(Roll *r, const int *column) {
  const scModel *m = r->s->model;
  bool ok = true;
  for (int i = 0; ok && i < m->nsid + m->ndamper; ++i) {
    int j = i < m->nsid ? m->sid[i].joint : m->damper[i - m->nsid].joint;
    const char *name = i < m->nsid ? m->sid[i].name : m->damper[i - m->nsid].name;
    if (column[j] < 0) continue;
    double *row = new_row(r, name, 0.0);
    if ((ok = row != NULL)) row[column[j]] = 1.0;
  }
  return ok;
}

// Column scales: 1 for the driveline's joints, 1e-3 (a weight of 1e6 in
// the squared norm) for the rest.
static void joint_scales(const scModel *m, const int *column, double *scale) {
  for (int j = 0; j < m->njoint; ++j)
    if (column[j] >= 0) scale[column[j]] = 1e-3;
  int drive[4];
  for (int i = 0; i < m->ntire + m->ngear + m->nclutch + m->nengine; ++i) {
    int nj = 1;
    if (i < m->ntire) {
      drive[0] = m->tire[i].joint;
    } else if (i < m->ntire + m->ngear) {
      const scGear *g = &m->gear[i - m->ntire];
      drive[0] = g->joint1, drive[1] = g->joint2, nj = 2;
    } else if (i < m->ntire + m->ngear + m->nclutch) {
      const scClutch *c = &m->clutch[i - m->ntire - m->ngear];
      drive[0] = c->joint1, drive[1] = c->joint2, nj = 2;
    } else {
      drive[0] = m->engine[i - m->ntire - m->ngear - m->nclutch].crank;
    }
    for (int k = 0; k < nj; ++k)
      if (drive[k] >= 0 && column[drive[k]] >= 0) scale[column[drive[k]]] = 1.0;
  }
}

static bool build_rows(Roll *r, const int *column) {
  const scSim *s = r->s;
  const scModel *m = s->model;
  bool ok = held_rows(r, column);
  for (int i = 0; ok && i < m->ntire; ++i) { // no slip at the contact
    double p[3], l[3], nt[3];
    if (!scs_tire_contact(s, i, p, l, nt)) continue;
    int wb = m->link[m->joint[m->tire[i].joint].child].body;
    ok = point_row(r, m->tire[i].name, wb, -1, p, l);
  }
  for (int i = 0; ok && i < m->nloop; ++i) ok = loop_rows(r, &m->loop[i]);
  for (int g = 0; ok && g < m->ngear; ++g) { // ratio rel1.a1 = rel2.a2
    const scGear *gr = &m->gear[g];
    if (!scs_gear_engaged(s, g)) continue;
    double p1[3], a1[3], p2[3], a2[3], ah[3];
    scs_joint_line(s, gr->joint1, p1, a1);
    scs_joint_line(s, gr->joint2, p2, a2);
    int b1 = m->link[m->joint[gr->joint1].child].body;
    int b2 = m->link[m->joint[gr->joint2].child].body;
    int h = scs_gear_housing(s, g);
    double *row = new_row(r, gr->name, 0.0);
    if (!(ok = row != NULL)) break;
    double c1[3], c2[3];
    for (int k = 0; k < 3; ++k) {
      c1[k] = gr->ratio * a1[k];
      c2[k] = -a2[k];
      ah[k] = -c1[k] - c2[k];
    }
    add_term(r, row, b1, c1, kZero);
    add_term(r, row, b2, c2, kZero);
    add_term(r, row, h, ah, kZero);
  }
  for (int c = 0; ok && c < m->nclutch; ++c) { // engaged: no slip
    if (!scs_clutch_engaged(s, c)) continue;
    const scClutch *cl = &m->clutch[c];
    double p[3], a[3];
    scs_joint_line(s, cl->joint1, p, a);
    ok = angular_row(r, cl->name, m->link[m->joint[cl->joint1].child].body,
                     m->link[m->joint[cl->joint2].child].body, a);
  }
  for (int i = 0; ok && i < m->nshaft; ++i) { // no twist rate
    const scShaft *sh = &m->shaft[i];
    double p1[3], p2[3], ax[3];
    scPose f1 = sh->link1 < 0 ? sc_pose_identity()
                              : scs_link_world(s, sh->link1);
    scPose f2 = scs_link_world(s, sh->link2);
    point_world(&f1, sh->point1, p1);
    point_world(&f2, sh->point2, p2);
    for (int k = 0; k < 3; ++k) ax[k] = p2[k] - p1[k];
    if (!sc_vec3_unit(ax)) continue;
    ok = angular_row(r, sh->name, body_of_link(m, sh->link1),
                     body_of_link(m, sh->link2), ax);
  }
  return ok;
}

static void set_velocities(Roll *r, const double *q) {
  scSim *s = (scSim *)r->s;
  int n = r->sys.n;
  for (int b = 0; b < r->nbody; ++b) {
    dBodyID id = s->body[b];
    // a reduced rotor's kinematic body too: the rotors' kind reads its
    // hinge's rate back (rotors.c, restart)
    if (!id || !r->set[b] ||
        (dBodyIsKinematic(id) && !s->model->body[b].rotor))
      continue;
    const double *t = screw_of(r, b);
    double w[3], v0[3];
    for (int k = 0; k < 3; ++k) {
      w[k] = 0.0;
      v0[k] = r->base[k];
      for (int c = 0; c < n; ++c)
        w[k] += t[k * n + c] * q[c], v0[k] += t[(3 + k) * n + c] * q[c];
    }
    scs_set_body_motion(s, b, w, v0);
  }
}

bool sc_sim_roll(scSim *s, double speed, scError *err) {
  if (!sc_sim_roll_check(s, err)) return false;
  const scModel *m = s->model;
  if (!(fabs(speed) <= SC_MAX_INITIAL_SPEED)) {
    sc_error_set(err, "initial speed %g m/s: beyond -100..100 m/s", speed);
    return false;
  }
  double forward[3];
  if (!road_direction(s, forward)) {
    sc_error_set(err, "initial speed: no tire touches the road");
    return false;
  }
  Roll r = {.s = s, .nbody = m->nbody};
  int *column = sc_calloc((size_t)m->njoint + 1, sizeof *column);
  for (int j = 0; column && j < m->njoint; ++j) {
    dJointID id = s->joint_id[j];
    bool moves = id && (dJointGetType(id) == dJointTypeHinge ||
                        dJointGetType(id) == dJointTypeSlider);
    column[j] = moves ? r.sys.n++ : -1;
  }
  for (int k = 0; k < 3; ++k) r.base[k] = speed * forward[k];
  int n = r.sys.n;
  r.t = sc_calloc((size_t)m->nbody * 6 * (size_t)n + 1, sizeof *r.t);
  r.set = sc_calloc((size_t)m->nbody + 1, sizeof *r.set);
  double *q = sc_calloc((size_t)n + 1, sizeof *q);
  double *scale = sc_calloc((size_t)n + 1, sizeof *scale);
  bool ok = column && r.t && r.set && q && scale;
  if (ok) {
    propagate(&r, column);
    joint_scales(m, column, scale);
    ok = build_rows(&r, column) && min_norm_solve(&r.sys, scale, q);
  }
  if (!ok) {
    sc_error_set(err, "out of memory");
  } else {
    // The constraints hold to rounding unless they contradict each other
    // (two driven wheels of different radii on one locked axle).
    double worst = 0.0;
    int at = worst_row(&r.sys, q, &worst);
    double tol = 1e-6 * (fabs(speed) > 1.0 ? fabs(speed) : 1.0);
    if (at >= 0 && worst > tol) {
      sc_error_set(err, "initial speed: '%s' cannot move with the rest at "
                        "%g m/s (velocity mismatch %.3g m/s or rad/s): the "
                        "tires, gears, clutches and shafts contradict each "
                        "other", r.sys.what[at], speed, worst);
      ok = false;
    } else {
      set_velocities(&r, q);
      scs_restart_kinds(s); // the new rates did not turn anything yet
    }
  }
  free(column), free(r.t), free(r.set), free(q), free(scale);
  free(r.sys.a), free(r.sys.rhs), free(r.sys.what);
  return ok;
}
