// sidcar:gear on ODE's transmission joint (dJointCreateTransmission): one
// mesh between the child bodies of two hinges. ODE constrains the two
// contact-point velocities along the tooth normal (linear and angular
// parts) and measures the phase of each gear against the line of centres,
// so a rigid motion common to both gears cancels: the rates it couples are
// relative to the housing, the body both axes are fixed in (a gearbox on
// its mounts, a differential carrier). Parallel axes use ODE's
// parallel-axes mode, intersecting axes (bevel gears) its
// intersecting-axes mode. docs/urdf-extensions.md, docs/driveline.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/vec3.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

// One mesh at run time.
typedef struct GearElement {
  dJointID joint;     // ODE transmission joint
  int housing;        // model body both axes are fixed in
  bool bevel;         // intersecting axes (else parallel)
  bool engaged;       // enabled in ODE now
  dJointFeedback fb;  // ODE's constraint force of the last step
  double torque;      // mesh torque on joint2's child about axis 2 [N m]
  double engaged_rec; // 1 engaged, 0 not (recorded)
} GearElement;

typedef struct Gears {
  scSim *sim;
  GearElement *e;     // model ngear
  int gear_in;        // input id of `gear`, -1 without selectable meshes
} Gears;

static const double kLineTol = 1e-6;  // [m] two lines meet or coincide
static const double kAxisTol = 1e-9;  // [-] |a1 x a2| of parallel axes
static const double kCone = 0.1;      // [m] bevel cone distance (below)

static bool same_line(const double p[3], const double a[3], const double q[3],
                      const double b[3]) {
  double c[3], d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, e[3];
  sc_vec3_cross(a, b, c);
  sc_vec3_cross(a, d, e); // distance of q from line (p, a)
  return sqrt(sc_vec3_dot(c, c)) <= kAxisTol && sqrt(sc_vec3_dot(e, e)) <= kLineTol;
}

static bool is_hinge(const scJoint *j) {
  return j->type == SC_JOINT_REVOLUTE || j->type == SC_JOINT_CONTINUOUS;
}

// Marks the bodies a hinge's axis line is fixed in: its parent, and every
// body joined to one of those by a hinge on the same line.
static void line_bodies(const scSim *s, int joint, bool *in) {
  const scModel *m = s->model;
  double p[3], a[3];
  scs_joint_line(s, joint, p, a);
  memset(in, 0, (size_t)m->nbody * sizeof *in);
  in[m->link[m->joint[joint].parent].body] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int k = 0; k < m->njoint; ++k) {
      const scJoint *jk = &m->joint[k];
      int pb = m->link[jk->parent].body, cb = m->link[jk->child].body;
      if (!is_hinge(jk) || in[pb] == in[cb]) continue;
      double q[3], b[3];
      scs_joint_line(s, k, q, b);
      if (!same_line(p, a, q, b)) continue;
      in[pb] = in[cb] = true;
      grew = true;
    }
  }
}

// The housing: a body both axes are fixed in, other than the two gears;
// -1 if there is none, -2 when out of memory.
static int find_housing(const scSim *s, const scGear *g) {
  const scModel *m = s->model;
  bool *in1 = sc_calloc((size_t)m->nbody, sizeof *in1);
  bool *in2 = sc_calloc((size_t)m->nbody, sizeof *in2);
  int h = in1 && in2 ? -1 : -2;
  if (in1 && in2) {
    line_bodies(s, g->joint1, in1);
    line_bodies(s, g->joint2, in2);
    int c1 = m->link[m->joint[g->joint1].child].body;
    int c2 = m->link[m->joint[g->joint2].child].body;
    for (int b = 0; b < m->nbody && h < 0; ++b)
      if (in1[b] && in2[b] && b != c1 && b != c2) h = b;
  }
  free(in1);
  free(in2);
  return h;
}

// Parallel axes: anchor 2 on axis 2 in the plane of anchor 1, normal to
// the axes. Joint rates r_i = w_i . a_i; ODE's one external mesh gives
// w2 . a1 = -rho w1 . a1, so r2 = ratio r1 needs rho = -ratio sign(dot).
static bool place_parallel(const scSim *s, const scGear *g, dJointID id,
                           const char **why) {
  double p1[3], a1[3], p2[3], a2[3], d[3], along = 0.0, dist = 0.0;
  scs_joint_line(s, g->joint1, p1, a1);
  scs_joint_line(s, g->joint2, p2, a2);
  for (int k = 0; k < 3; ++k) along += (p2[k] - p1[k]) * a1[k];
  for (int k = 0; k < 3; ++k) {
    d[k] = p2[k] - p1[k] - along * a1[k];
    dist += d[k] * d[k];
  }
  dist = sqrt(dist);
  if (!(dist > kLineTol)) {
    *why = "are coaxial; a mesh needs two axes apart (the centre distance) "
           "or intersecting (bevel gears)";
    return false;
  }
  double rho = -g->ratio * (sc_vec3_dot(a1, a2) > 0 ? 1.0 : -1.0);
  if (!(rho > 0.0)) {
    *why = "are parallel: one mesh turns the shafts opposite ways, this "
           "ratio the same way (give a negative ratio, or two gears)";
    return false;
  }
  dJointSetTransmissionMode(id, dTransmissionParallelAxes);
  dJointSetTransmissionAnchor1(id, p1[0], p1[1], p1[2]);
  dJointSetTransmissionAnchor2(id, p1[0] + d[0], p1[1] + d[1], p1[2] + d[2]);
  dJointSetTransmissionAxis(id, a1[0], a1[1], a1[2]);
  dJointSetTransmissionRatio(id, rho);
  // ODE's backlash is a length at the pitch point, free for |delta| <
  // backlash: the total play at gear 2 is 2 backlash / r2, r2 =
  // dist / (1 + rho).
  dJointSetTransmissionBacklash(id, 0.5 * g->backlash * dist / (1.0 + rho));
  return true;
}

// Intersecting axes (bevel gears): the pitch cones share the apex X, the
// axes' intersection. Gear i sits on the side e_i = s_i a_i of X with its
// pitch circle's centre at anchor_i = X + L cos(gamma_i) e_i (cone
// half-angles gamma_1 + gamma_2 = Sigma, the angle between e_1 and e_2;
// radii r_i = L sin(gamma_i)); ODE puts the contact where both pitch planes
// and the plane of the axes meet. Rolling cones turn oppositely about
// e_1, e_2: w2 = -(r1 / r2) w1, so ratio = -s1 s2 r1 / r2: s2 = 1 and
// s1 = -sign(ratio). ODE's phase error has the velocity constraint's sign
// only with its axes pointing from the anchors to the apex (n_i = -e_i)
// and n1 . n2 >= 0 (else it flips axis 1): so the mesh takes the acute
// side of the axes, Sigma <= 90 deg (tests/sim/gear_car_test.c: axes the
// other way diverge at once; without the tilt below a 90 deg mesh may
// flip). L only scales the tooth force, not the torques about the axes.
static bool place_bevel(const scSim *s, const scGear *g, dJointID id,
                        const char **why) {
  double p1[3], a1[3], p2[3], a2[3], n[3], w[3];
  scs_joint_line(s, g->joint1, p1, a1);
  scs_joint_line(s, g->joint2, p2, a2);
  sc_vec3_cross(a1, a2, n);
  double sn = sqrt(sc_vec3_dot(n, n)), c12 = sc_vec3_dot(a1, a2);
  for (int k = 0; k < 3; ++k) w[k] = p1[k] - p2[k];
  if (fabs(sc_vec3_dot(w, n)) / sn > kLineTol) {
    *why = "are neither parallel nor intersecting (skew axes: no "
           "sidcar:gear for them)";
    return false;
  }
  // X: the midpoint of the lines' nearest points.
  double d = sc_vec3_dot(a1, w), e = sc_vec3_dot(a2, w), den = 1.0 - c12 * c12;
  double t1 = (c12 * e - d) / den, t2 = (e - c12 * d) / den, X[3];
  for (int k = 0; k < 3; ++k)
    X[k] = 0.5 * (p1[k] + t1 * a1[k] + p2[k] + t2 * a2[k]);
  double s1 = g->ratio > 0 ? -1.0 : 1.0;
  if (fabs(c12) > kAxisTol && s1 * c12 < 0.0) {
    *why = "meet at an angle where this ratio puts the mesh on the obtuse "
           "side, which ODE's intersecting-axes mode does not keep (the "
           "ratio's sign must be opposite to that of axis1 . axis2)";
    return false;
  }
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) e1[k] = s1 * a1[k], e2[k] = a2[k];
  double sigma = acos(fmin(1.0, sc_vec3_dot(e1, e2))), q = fabs(g->ratio);
  double g1 = atan2(q * sin(sigma), 1.0 + q * cos(sigma)), g2 = sigma - g1;
  double n1[3], n2[3], A1[3], A2[3];
  for (int k = 0; k < 3; ++k) {
    A1[k] = X[k] + kCone * cos(g1) * e1[k];
    A2[k] = X[k] + kCone * cos(g2) * e2[k];
    // Tilted 1e-9 towards n2: n1 . n2 > 0 beyond round-off at 90 deg.
    n1[k] = -e1[k] - 1e-9 * e2[k];
    n2[k] = -e2[k];
  }
  dJointSetTransmissionMode(id, dTransmissionIntersectingAxes);
  dJointSetTransmissionAnchor1(id, A1[0], A1[1], A1[2]);
  dJointSetTransmissionAnchor2(id, A2[0], A2[1], A2[2]);
  dJointSetTransmissionAxis1(id, n1[0], n1[1], n1[2]);
  dJointSetTransmissionAxis2(id, n2[0], n2[1], n2[2]);
  dJointSetTransmissionBacklash(id, 0.5 * g->backlash * kCone * sin(g2));
  return true;
}

// Sets the mesh's geometry from the joints' lines now; ODE takes a new
// phase reference (zero error) at its next step.
static bool place(const scSim *s, const Gears *k, int i, const char **why) {
  const GearElement *ge = &k->e[i];
  const scGear *g = &s->model->gear[i];
  return ge->bevel ? place_bevel(s, g, ge->joint, why)
                   : place_parallel(s, g, ge->joint, why);
}

static bool add_probes(scSim *s, Gears *k, int i, scError *err) {
  const scGear *g = &s->model->gear[i];
  char name[128];
  snprintf(name, sizeof name, "%.80s.torque[N*m]", g->name);
  if (!sc_sim_add_probe(s, name, &k->e[i].torque, err)) return false;
  if (!g->select) return true;
  snprintf(name, sizeof name, "%.80s.engaged[-]", g->name);
  return sc_sim_add_probe(s, name, &k->e[i].engaged_rec, err);
}

static void select_gear(void *element, double value);

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  Gears *k = sc_calloc(1, sizeof *k);
  *data = k;
  if (k) k->e = sc_calloc((size_t)m->ngear, sizeof *k->e);
  if (!k || !k->e) {
    sc_error_set(err, "out of memory");
    return false;
  }
  k->sim = s;
  k->gear_in = -1;
  int top = 0; // the highest gear a mesh selects
  for (int i = 0; i < m->ngear; ++i) {
    const scGear *g = &m->gear[i];
    const scJoint *j1 = &m->joint[g->joint1], *j2 = &m->joint[g->joint2];
    GearElement *ge = &k->e[i];
    dBodyID b1 = sc_sim_link_body(s, j1->child);
    dBodyID b2 = sc_sim_link_body(s, j2->child);
    if (!b1 || !b2 || b1 == b2) {
      sc_error_set(err, "%s:%d: gear '%s': joints '%s' and '%s' must turn two "
                        "different moving bodies", m->path, g->line, g->name,
                   j1->name, j2->name);
      return false;
    }
    ge->housing = find_housing(s, g);
    if (ge->housing == -2) {
      sc_error_set(err, "out of memory");
      return false;
    }
    if (ge->housing < 0) {
      sc_error_set(err, "%s:%d: gear '%s': the axes of '%s' and '%s' are not "
                        "fixed in one body (a housing): hinge both on one "
                        "body, or on bodies joined by hinges on the same "
                        "axis line", m->path, g->line, g->name, j1->name,
                   j2->name);
      return false;
    }
    double p1[3], a1[3], p2[3], a2[3], c[3];
    scs_joint_line(s, g->joint1, p1, a1);
    scs_joint_line(s, g->joint2, p2, a2);
    sc_vec3_cross(a1, a2, c);
    ge->bevel = sqrt(sc_vec3_dot(c, c)) > kAxisTol;
    ge->joint = dJointCreateTransmission(s->world, s->joints);
    dJointAttach(ge->joint, b1, b2);
    dJointSetFeedback(ge->joint, &ge->fb);
    const char *why = "";
    if (!place(s, k, i, &why)) {
      sc_error_set(err, "%s:%d: gear '%s': the axes of '%s' and '%s' %s",
                   m->path, g->line, g->name, j1->name, j2->name, why);
      return false;
    }
    ge->engaged = g->select == 0; // selectable meshes start in neutral
    if (!ge->engaged) dJointDisable(ge->joint);
    ge->engaged_rec = ge->engaged ? 1.0 : 0.0;
    if (g->select > top) top = g->select;
    if (!add_probes(s, k, i, err)) return false;
  }
  if (top > 0) { // a gearbox: the input `gear`, 0 neutral (the start)
    scSimInputDef def = {.name = "gear", .unit = "-", .lo = 0.0,
                         .hi = (double)top, .whole = true,
                         .changed = select_gear, .element = k};
    if ((k->gear_in = sc_sim_add_input(s, &def, err)) < 0) return false;
  }
  return true;
}

// The mesh torque on joint 2's child about its axis line: ODE's feedback
// torque is about the body's centre of mass, so add the force's moment.
static void after(scSim *s, void *data) {
  Gears *k = data;
  for (int i = 0; i < s->model->ngear; ++i) {
    GearElement *ge = &k->e[i];
    ge->torque = 0.0;
    if (!ge->engaged) continue;
    double p[3], a[3], r[3], mf[3];
    scs_joint_line(s, s->model->gear[i].joint2, p, a);
    const dReal *com = dBodyGetPosition(dJointGetBody(ge->joint, 1));
    for (int c = 0; c < 3; ++c) r[c] = com[c] - p[c];
    double f[3] = {ge->fb.f2[0], ge->fb.f2[1], ge->fb.f2[2]};
    double t[3] = {ge->fb.t2[0], ge->fb.t2[1], ge->fb.t2[2]};
    sc_vec3_cross(r, f, mf);
    for (int c = 0; c < 3; ++c) t[c] += mf[c];
    ge->torque = sc_vec3_dot(t, a);
  }
}

// The static equilibrium with free play is not unique, and a shaft in its
// backlash gap, held by nothing else (neutral), bounces between the flanks
// instead of settling: the meshes settle without play, then take it back
// with a fresh reference, so each run starts mid-gap.
static void settle(scSim *s, void *data, bool begin) {
  Gears *k = data;
  for (int i = 0; i < s->model->ngear; ++i) {
    const char *why = "";
    if (begin) dJointSetTransmissionBacklash(k->e[i].joint, 0.0);
    else place(s, k, i, &why); // checked when built
  }
}

bool scs_gear_engaged(const scSim *s, int g) {
  const Gears *k = sc_sim_kind_data(s, &sc_kind_gear);
  return k && g >= 0 && g < s->model->ngear && k->e[g].engaged;
}

void scs_gear_set_torque(scSim *s, int g, double torque) {
  Gears *k = sc_sim_kind_data(s, &sc_kind_gear);
  if (k && g >= 0 && g < s->model->ngear) k->e[g].torque = torque;
}

const bool *scs_gear_engaged_flag(const scSim *s, int g) {
  const Gears *k = sc_sim_kind_data(s, &sc_kind_gear);
  return k && g >= 0 && g < s->model->ngear ? &k->e[g].engaged : NULL;
}

dJointID scs_gear_joint(const scSim *s, int g) {
  const Gears *k = sc_sim_kind_data(s, &sc_kind_gear);
  return k && g >= 0 && g < s->model->ngear ? k->e[g].joint : 0;
}

int scs_gear_housing(const scSim *s, int g) {
  const Gears *k = sc_sim_kind_data(s, &sc_kind_gear);
  return k->e[g].housing;
}

// The input `gear` changed: engage the meshes that select it (and those
// without `select`), disengage the other selectable ones, at once.
static void select_gear(void *element, double value) {
  Gears *k = element;
  const scSim *s = k->sim;
  int gear = (int)value;
  for (int i = 0; i < s->model->ngear; ++i) {
    GearElement *ge = &k->e[i];
    int sel = s->model->gear[i].select;
    bool want = sel == 0 || sel == gear;
    if (want == ge->engaged) continue;
    const char *why = "";
    // A fresh reference from the lines now: the mesh engages at zero phase
    // error and ODE's velocity row matches the speeds in one step.
    if (want && !place(s, k, i, &why)) continue; // checked when built
    if (want) dJointEnable(ge->joint);
    else dJointDisable(ge->joint);
    ge->engaged = want;
    ge->engaged_rec = want ? 1.0 : 0.0;
    if (!want) ge->torque = 0.0;
  }
}

static void destroy(scSim *s, void *data) {
  (void)s;
  Gears *k = data;
  if (!k) return;
  free(k->e);
  free(k);
}

// The run state (sidcar/sim_state.h): which meshes are engaged, the ODE
// constraint force read and the recorded torque. A mesh's anchors are
// set again on the loaded pose, as at the settle's end.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  Gears *k = data;
  for (int i = 0; i < s->model->ngear; ++i) {
    SC_STATE_PUT(w, k->e[i].engaged);
    SC_STATE_PUT(w, k->e[i].fb);
    SC_STATE_PUT(w, k->e[i].torque);
    SC_STATE_PUT(w, k->e[i].engaged_rec);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  Gears *k = data;
  for (int i = 0; i < s->model->ngear; ++i) {
    GearElement *ge = &k->e[i];
    if (!SC_STATE_GET(r, ge->engaged) || !SC_STATE_GET(r, ge->fb) ||
        !SC_STATE_GET(r, ge->torque) || !SC_STATE_GET(r, ge->engaged_rec))
      return false;
    if (ge->engaged) dJointEnable(ge->joint);
    else dJointDisable(ge->joint);
    const char *why = "";
    place(s, k, i, &why); // checked when built
  }
  return true;
}

const scSimKind sc_kind_gear = {.name = "gear", .build = build,
                                .after = after, .settle = settle,
                                .destroy = destroy,
    .save = save_state, .load = load_state};
