// The run's state as a vector and the Jacobian of its whole step by finite
// differences (sidcar/sim_linear.h, docs/modes.md): `sidcar modes`
// linearises about the static equilibrium with the simulator's own step,
// so constraints (and their drift correction), gravity, the mounts'
// preload and every force element are in it as a run has them.
#include "sidcar/sim_linear.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

enum { kSaved = 13 }; // doubles saved a body: p[3], q[4], v[3], w[3]

static bool moving(const scSim *s, int b) {
  return s->body[b] && !dBodyIsKinematic(s->body[b]);
}

int sc_sim_moving_count(const scSim *s) {
  int n = 0;
  for (int b = 0; b < s->model->nbody; ++b) n += moving(s, b);
  return n;
}

int sc_sim_moving_body(const scSim *s, int k) {
  for (int b = 0; b < s->model->nbody; ++b)
    if (moving(s, b) && k-- == 0) return b;
  return -1;
}

double *sc_sim_state_save(const scSim *s) {
  int n = s->model->nbody;
  double *out = sc_calloc((size_t)(n > 0 ? n : 1), kSaved * sizeof *out);
  if (!out) return NULL;
  for (int b = 0; b < n; ++b) {
    if (!s->body[b]) continue;
    double *o = out + (size_t)b * kSaved;
    memcpy(o, dBodyGetPosition(s->body[b]), 3 * sizeof *o);
    memcpy(o + 3, dBodyGetQuaternion(s->body[b]), 4 * sizeof *o);
    memcpy(o + 7, dBodyGetLinearVel(s->body[b]), 3 * sizeof *o);
    memcpy(o + 10, dBodyGetAngularVel(s->body[b]), 3 * sizeof *o);
  }
  return out;
}

void sc_sim_state_restore(scSim *s, const double *saved) {
  for (int b = 0; b < s->model->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!id) continue;
    const double *o = saved + (size_t)b * kSaved;
    dBodySetPosition(id, o[0], o[1], o[2]);
    dQuaternion q = {o[3], o[4], o[5], o[6]};
    dBodySetQuaternion(id, q);
    dBodySetLinearVel(id, o[7], o[8], o[9]);
    dBodySetAngularVel(id, o[10], o[11], o[12]);
    dBodySetForce(id, 0, 0, 0);
    dBodySetTorque(id, 0, 0, 0);
  }
}

bool sc_sim_lock_joint(scSim *s, int joint, scError *err) {
  const scModel *m = s->model;
  dJointID j = (joint >= 0 && joint < m->njoint) ? s->joint_id[joint] : 0;
  int type = j ? (int)dJointGetType(j) : -1;
  if (type == dJointTypeHinge) {
    double a = dJointGetHingeAngle(j);
    dJointSetHingeParam(j, dParamHiStop, a); // hi first: lo <= hi always
    dJointSetHingeParam(j, dParamLoStop, a);
    return true;
  }
  if (type == dJointTypeSlider) {
    double x = dJointGetSliderPosition(j);
    dJointSetSliderParam(j, dParamHiStop, x);
    dJointSetSliderParam(j, dParamLoStop, x);
    return true;
  }
  sc_error_set(err, "joint '%s' cannot be locked: it is not a simulated "
                    "hinge or slider (fixed, floating or driven)",
               joint >= 0 && joint < m->njoint ? m->joint[joint].name : "?");
  return false;
}

void sc_sim_hold_body(scSim *s, int body) {
  dBodyID id = body >= 0 && body < s->model->nbody ? s->body[body] : 0;
  if (!id) return;
  dBodySetLinearVel(id, 0, 0, 0);
  dBodySetAngularVel(id, 0, 0, 0);
  dBodySetKinematic(id);
}

extern const scSimKind sc_kind_engine;

void sc_sim_hold_engines(scSim *s) {
  void *data = sc_sim_kind_data(s, &sc_kind_engine);
  if (data) sc_kind_engine.settle(s, data, true);
}

// Tangent of body b's state against the saved one (o): 12 values.
static void tangent(dBodyID id, const double *o, double out[12]) {
  const dReal *p = dBodyGetPosition(id), *q = dBodyGetQuaternion(id);
  const dReal *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
  double q1[4] = {q[0], q[1], q[2], q[3]}, q0c[4], dq[4];
  double q0[4] = {o[3], o[4], o[5], o[6]};
  sc_quat_conj(q0, q0c);
  sc_quat_mul(q1, q0c, dq); // R R0^T as a quaternion
  if (dq[0] < 0.0)
    for (int i = 0; i < 4; ++i) dq[i] = -dq[i];
  double sn = sqrt(dq[1] * dq[1] + dq[2] * dq[2] + dq[3] * dq[3]);
  double f = sn > 0.0 ? 2.0 * atan2(sn, dq[0]) / sn : 2.0;
  for (int i = 0; i < 3; ++i) {
    out[i] = p[i] - o[i];
    out[3 + i] = f * dq[1 + i];
    out[6 + i] = v[i] - o[7 + i];
    out[9 + i] = w[i] - o[10 + i];
  }
}

// Perturbs component c (0..11) of body id by e from the saved state o.
static void perturb(dBodyID id, const double *o, int c, double e) {
  if (c < 3) {
    double p[3] = {o[0], o[1], o[2]};
    p[c] += e;
    dBodySetPosition(id, p[0], p[1], p[2]);
  } else if (c < 6) {
    double axis[3] = {0, 0, 0}, dq[4], q[4], q0[4] = {o[3], o[4], o[5], o[6]};
    axis[c - 3] = 1.0;
    sc_quat_axis_angle(axis, e, dq);
    sc_quat_mul(dq, q0, q); // world-frame rotation: R = exp(e) R0
    dQuaternion dqo = {q[0], q[1], q[2], q[3]};
    dBodySetQuaternion(id, dqo);
  } else if (c < 9) {
    double v[3] = {o[7], o[8], o[9]};
    v[c - 6] += e;
    dBodySetLinearVel(id, v[0], v[1], v[2]);
  } else {
    double w[3] = {o[10], o[11], o[12]};
    w[c - 9] += e;
    dBodySetAngularVel(id, w[0], w[1], w[2]);
  }
}

// The kinds' own coordinates (scSimKind.coords), in table order: how
// many, or their values into x.
static int coords_get(const scSim *s, double *x) {
  int n = 0;
  for (int k = 0; k < s->nkind; ++k) {
    const scSimKind *kind = s->kind[k].kind;
    if (kind->coords) n += kind->coords(s, s->kind[k].data, x ? x + n : NULL);
  }
  return n;
}

static void coords_set(scSim *s, const double *x) {
  int n = 0;
  for (int k = 0; k < s->nkind; ++k) {
    const scSimKind *kind = s->kind[k].kind;
    if (!kind->coords) continue;
    int m = kind->coords(s, s->kind[k].data, NULL);
    if (m > 0 && kind->set_coords) kind->set_coords(s, s->kind[k].data, x + n);
    n += m;
  }
}

// The kind whose coordinate number i is (for messages).
static const char *coord_kind(const scSim *s, int i) {
  for (int k = 0, n = 0; k < s->nkind; ++k) {
    const scSimKind *kind = s->kind[k].kind;
    if (kind->coords) n += kind->coords(s, s->kind[k].data, NULL);
    if (i < n) return kind->name;
  }
  return "?";
}

int sc_sim_linear_size(const scSim *s) {
  return 12 * sc_sim_moving_count(s) + coords_get(s, NULL);
}

// Where a step starts from: the bodies, every kind's run state, the
// kinds' coordinates.
typedef struct Start {
  double *bodies;       // sc_sim_state_save
  unsigned char *kinds; // scs_kinds_snapshot
  size_t nkinds;
  double *coords;
  int ncoord;
  double *work; // the coordinates of one evaluation
} Start;

// One step from the start with component c of the state perturbed by e
// (c < 0: none; the bodies' 12 each, then the coordinates); the tangent
// of every moving body against `after` (the unperturbed step's end) and
// the coordinates' change from after_coords (NULL: their values) into out.
static bool step_from(scSim *s, const Start *st, const double *after,
                      const double *after_coords, int c, double e,
                      double *out, scError *err) {
  sc_sim_state_restore(s, st->bodies);
  if (!scs_kinds_put_back(s, st->kinds, st->nkinds)) {
    sc_error_set(err, "an element kind refused its own saved state");
    return false;
  }
  int nb = 12 * sc_sim_moving_count(s);
  memcpy(st->work, st->coords, sizeof *st->work * (size_t)st->ncoord);
  if (c >= nb) st->work[c - nb] += e;
  coords_set(s, st->work);
  if (c >= 0 && c < nb) {
    int b = sc_sim_moving_body(s, c / 12);
    perturb(s->body[b], st->bodies + (size_t)b * kSaved, c % 12, e);
  }
  double time = s->time;
  long steps = s->steps;
  bool ok = sc_sim_step(s, err);
  s->time = time; // the map is of one step: the clock stays
  s->steps = steps;
  if (!ok) return false;
  for (int i = 0, b; (b = sc_sim_moving_body(s, i)) >= 0; ++i)
    tangent(s->body[b], after + (size_t)b * kSaved, out + 12 * i);
  coords_get(s, out + nb);
  if (after_coords)
    for (int i = 0; i < st->ncoord; ++i) out[nb + i] -= after_coords[i];
  return true;
}

// False (message naming the body or the kind) unless the change d (n) of
// an unperturbed step against the first is 0.
static bool repeats(const scSim *s, const double *d, int n, const char *when,
                    scError *err) {
  int nb = 12 * sc_sim_moving_count(s);
  for (int i = 0; i < n; ++i) {
    if (fabs(d[i]) <= 1e-12) continue;
    if (i >= nb) {
      sc_error_set(err, "the step does not repeat %s (a coordinate of kind "
                        "'%s' differs by %.3g)", when, coord_kind(s, i - nb),
                   d[i]);
      return false;
    }
    int b = sc_sim_moving_body(s, i / 12);
    sc_error_set(err, "the step does not repeat %s (body '%s' differs by "
                      "%.3g): an element keeps a state the linearisation "
                      "cannot reset", when,
                 s->model->link[s->model->body[b].root_link].name, d[i]);
    return false;
  }
  return true;
}

bool sc_sim_step_jacobian(scSim *s, double eps, double *A, scError *err) {
  int n = sc_sim_linear_size(s), nb = 12 * sc_sim_moving_count(s);
  Start st = {.bodies = sc_sim_state_save(s),
              .kinds = scs_kinds_snapshot(s, &st.nkinds),
              .ncoord = coords_get(s, NULL)};
  st.coords = sc_calloc((size_t)st.ncoord + 1, sizeof *st.coords);
  st.work = sc_calloc((size_t)st.ncoord + 1, sizeof *st.work);
  double *after = NULL, *after_coords = NULL;
  double *plus = sc_calloc((size_t)n + 1, sizeof *plus);
  double *minus = sc_calloc((size_t)n + 1, sizeof *minus);
  bool ok = st.bodies && st.kinds && st.coords && st.work && plus && minus;
  if (!ok) sc_error_set(err, "out of memory");
  if (ok) coords_get(s, st.coords);
  // The unperturbed step, before and after the perturbed ones: its end
  // state must repeat exactly, else some element keeps a state of its own
  // that a restore does not reset (or the perturbations moved it).
  if (ok) ok = step_from(s, &st, st.bodies, NULL, -1, 0.0, plus, err);
  if (ok) {
    after = sc_sim_state_save(s);
    after_coords = sc_calloc((size_t)st.ncoord + 1, sizeof *after_coords);
    ok = after && after_coords;
    if (!ok) sc_error_set(err, "out of memory");
  }
  if (ok) memcpy(after_coords, plus + nb, sizeof *after_coords * (size_t)st.ncoord);
  if (ok) ok = step_from(s, &st, after, after_coords, -1, 0.0, minus, err);
  if (ok) ok = repeats(s, minus, n, "from the same state", err);
  for (int col = 0; ok && col < n; ++col) {
    ok = step_from(s, &st, after, after_coords, col, eps, plus, err) &&
         step_from(s, &st, after, after_coords, col, -eps, minus, err);
    for (int row = 0; ok && row < n; ++row)
      A[(size_t)row * n + col] = (plus[row] - minus[row]) / (2.0 * eps);
  }
  if (ok) ok = step_from(s, &st, after, after_coords, -1, 0.0, minus, err);
  if (ok) ok = repeats(s, minus, n, "after the perturbed steps", err);
  if (st.bodies) sc_sim_state_restore(s, st.bodies);
  if (st.kinds && !scs_kinds_put_back(s, st.kinds, st.nkinds) && ok) {
    sc_error_set(err, "an element kind refused its own saved state");
    ok = false;
  }
  if (st.coords) coords_set(s, st.coords);
  free(st.bodies);
  free(st.kinds);
  free(st.coords);
  free(st.work);
  free(after);
  free(after_coords);
  free(plus);
  free(minus);
  return ok;
}
