// sidcar:tire at run time: the ODE face of the tire (sidcar/tire.h) on the
// wheel hinge's child body. The road is found through ODE's collision: a
// thin disc of the tire's radius on the wheel is collided with the road
// geoms (the run's ground plane, tilted by --slope, and the collision
// shapes of the links fixed to the world: ODE's own colliders, libccd's
// for the convex pairs); the deepest contact gives the local road plane
// the tire law rolls on. Law and conventions: docs/tire.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/vec3.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct TireElement {
  scOdeTire ode;
  dGeomID probe;        // the thin disc (in no space: no contact joints)
  dSpaceID road;        // the road geoms
  dBodyID carrier;      // the hub joint's parent (0: the world)
  double wheel_speed;   // wheel rate about the axle relative to the
                        // carrier, at the step's start [rad/s] (recorded)
} TireElement;

// Thin, so that a cambered wheel's disc edge is not deeper than the point
// of its mid-plane the law uses: (w / 2) sin(camber) stays below 1e-5 m.
static const double kProbeWidth = 1e-3; // [m]

typedef struct RoadHit {
  dContactGeom deepest;
  bool hit;
} RoadHit;

static void road_contact(void *data, dGeomID probe, dGeomID road) {
  RoadHit *h = data;
  dContactGeom cg[8];
  int n = dCollide(probe, road, 8, cg, sizeof cg[0]);
  for (int i = 0; i < n; ++i)
    if (!h->hit || cg[i].depth > h->deepest.depth) {
      h->deepest = cg[i];
      h->hit = true;
    }
}

// Sets the tire's road plane from the deepest contact of the disc: normal
// from the road towards the wheel, and the offset that gives the law the
// contact's depth as its penetration (r (n.e) - (n.c - offset) = depth).
// c: the wheel centre, a: the axle (world).
static void find_road(TireElement *t, const double c[3], const double a[3]) {
  scOdeTire *o = &t->ode;
  RoadHit h = {.hit = false};
  dSpaceCollide2(t->probe, (dGeomID)t->road, &h, road_contact);
  double *n = o->normal;
  if (!h.hit) {
    // Airborne: keep the last normal, the road a radius below the rim.
    o->offset = sc_vec3_dot(n, c) - 2.0 * o->params->radius;
    return;
  }
  double d[3], cp[3];
  for (int i = 0; i < 3; ++i) {
    d[i] = h.deepest.normal[i];
    cp[i] = c[i] - h.deepest.pos[i];
  }
  double len = sqrt(sc_vec3_dot(d, d)), side = sc_vec3_dot(d, cp);
  if (!(len > 0.0)) return;
  for (int i = 0; i < 3; ++i) n[i] = (side < 0.0 ? -d[i] : d[i]) / len;
  double na = sc_vec3_dot(n, a);
  double e[3] = {n[0] - na * a[0], n[1] - na * a[1], n[2] - na * a[2]};
  double el = sqrt(sc_vec3_dot(e, e));
  double ne = el > 0.0 ? sc_vec3_dot(n, e) / el : 0.0;
  o->offset = sc_vec3_dot(n, c) - o->params->radius * ne + h.deepest.depth;
}

// The wheel's rate about its axle a (world) relative to its carrier
// [rad/s].
static double wheel_speed(const TireElement *t, const double a[3]) {
  const dReal *w = dBodyGetAngularVel(t->ode.wheel);
  const dReal *wc = t->carrier ? dBodyGetAngularVel(t->carrier) : NULL;
  double rel[3];
  for (int i = 0; i < 3; ++i) rel[i] = w[i] - (wc ? wc[i] : 0.0);
  return sc_vec3_dot(rel, a);
}

static void tire_apply(void *element, double dt) {
  TireElement *t = element;
  dVector3 aw;
  dBodyVectorToWorld(t->ode.wheel, t->ode.axle_body[0], t->ode.axle_body[1],
                     t->ode.axle_body[2], aw);
  const dReal *cp = dBodyGetPosition(t->ode.wheel);
  double a[3] = {aw[0], aw[1], aw[2]}, c[3] = {cp[0], cp[1], cp[2]};
  t->wheel_speed = wheel_speed(t, a);
  find_road(t, c, a);
  sc_ode_tire_apply(&t->ode, dt);
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  TireElement *e = scs_kind_array(data, m->ntire, sizeof *e, err);
  if (!e) return false;
  double a = s->opt.slope_rad;
  const double normal[3] = {-sin(a), 0.0, cos(a)};
  for (int i = 0; i < m->ntire; ++i) {
    const scTire *d = &m->tire[i];
    const scJoint *jt = &m->joint[d->joint];
    dBodyID wheel = sc_sim_link_body(s, jt->child);
    if (!wheel) {
      sc_error_set(err, "%s:%d: tire '%s': the wheel of joint '%s' is not a "
                        "moving body", m->path, d->line, d->name, jt->name);
      return false;
    }
    // The joint axis is given in the child link frame.
    double axle[3];
    sc_quat_rotate(s->link_in_body[jt->child].q, jt->axis, axle);
    const char *why = "";
    if (!sc_ode_tire_init(&e[i].ode, wheel, axle, normal, 0.0,
                          &d->params, &why)) {
      sc_error_set(err, "%s:%d: tire '%s': %s", m->path, d->line, d->name,
                   why);
      return false;
    }
    // The disc along the axle (an ODE cylinder's axis is its local z).
    TireElement *te = &e[i];
    te->road = scs_collision_road(s);
    te->carrier = sc_sim_link_body(s, jt->parent);
    te->probe = dCreateCylinder(0, d->params.radius, kProbeWidth);
    dGeomSetBody(te->probe, wheel);
    dMatrix3 R;
    dRFromZAxis(R, axle[0], axle[1], axle[2]);
    dGeomSetOffsetRotation(te->probe, R);
    if (!sc_sim_add_force(s, d->name, tire_apply, te, NULL, 0, NULL, NULL,
                          err))
      return false;
    const scTireState *st = &te->ode.state;
    static const char *const what[] = {
        "load[N]", "slip_ratio[-]", "slip_angle[rad]", "fx[N]", "fy[N]",
        "speed[m/s]", "wheel_speed[rad/s]"};
    const double *src[] = {&st->load, &st->kappa, &st->alpha, &st->fx,
                           &st->fy,   &st->vx,    &te->wheel_speed};
    if (!sc_sim_add_probes(s, d->name, what, src, 7, err)) return false;
  }
  return true;
}

// The probes sit on bodies: before the world goes (reverse table order).
static void destroy(scSim *s, void *data) {
  TireElement *e = data;
  for (int i = 0; e && i < s->model->ntire; ++i)
    if (e[i].probe) dGeomDestroy(e[i].probe);
  free(e);
}

// The run state (sidcar/sim_state.h): the relaxation states and the last
// step's road, forces and speeds.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  TireElement *e = data;
  for (int i = 0; i < s->model->ntire; ++i) {
    SC_STATE_PUT(w, e[i].ode.normal);
    SC_STATE_PUT(w, e[i].ode.offset);
    SC_STATE_PUT(w, e[i].ode.state);
    SC_STATE_PUT(w, e[i].ode.contact);
    SC_STATE_PUT(w, e[i].ode.rolling_torque);
    SC_STATE_PUT(w, e[i].wheel_speed);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  TireElement *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->ntire; ++i)
    ok = ok && SC_STATE_GET(r, e[i].ode.normal) &&
         SC_STATE_GET(r, e[i].ode.offset) && SC_STATE_GET(r, e[i].ode.state) &&
         SC_STATE_GET(r, e[i].ode.contact) &&
         SC_STATE_GET(r, e[i].ode.rolling_torque) &&
         SC_STATE_GET(r, e[i].wheel_speed);
  return ok;
}

// Velocities were set (sc_sim_roll): the recorded wheel speed follows.
static void restart(scSim *s, void *data) {
  TireElement *e = data;
  for (int i = 0; i < s->model->ntire; ++i) {
    dVector3 aw;
    const scOdeTire *t = &e[i].ode;
    dBodyVectorToWorld(t->wheel, t->axle_body[0], t->axle_body[1],
                       t->axle_body[2], aw);
    double a[3] = {aw[0], aw[1], aw[2]};
    e[i].wheel_speed = wheel_speed(&e[i], a);
  }
}

// The linearisation's coordinates (sidcar/sim_linear.h): each tire's
// contact-patch deflections u, v [m], the springs that hold a car at rest
// fore-aft and sideways (docs/tire.md); none on a wheel that does not move.
static int coords(const scSim *s, void *data, double *x) {
  const TireElement *e = data;
  int n = 0;
  for (int i = 0; i < s->model->ntire; ++i) {
    if (dBodyIsKinematic(e[i].ode.wheel)) continue;
    if (x) {
      x[n] = e[i].ode.state.u;
      x[n + 1] = e[i].ode.state.v;
    }
    n += 2;
  }
  return n;
}

static void set_coords(scSim *s, void *data, const double *x) {
  TireElement *e = data;
  int n = 0;
  for (int i = 0; i < s->model->ntire; ++i) {
    if (dBodyIsKinematic(e[i].ode.wheel)) continue;
    e[i].ode.state.u = x[n];
    e[i].ode.state.v = x[n + 1];
    n += 2;
  }
}

const scSimKind sc_kind_tire = {.name = "tire", .build = build,
                                .restart = restart, .destroy = destroy,
    .save = save_state, .load = load_state,
    .coords = coords, .set_coords = set_coords};

const scTireState *sc_sim_tire_state(const scSim *s, int i) {
  const TireElement *e = sc_sim_kind_data(s, &sc_kind_tire);
  if (!e || i < 0 || i >= s->model->ntire) return NULL;
  return &e[i].ode.state;
}

int sc_sim_tire_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->ntire; ++i)
    if (strcmp(s->model->tire[i].name, name) == 0) return i;
  return -1;
}

bool scs_tire_contact(const scSim *s, int i, double contact[3],
                      double forward[3], double normal[3]) {
  const TireElement *e = sc_sim_kind_data(s, &sc_kind_tire);
  if (!e || i < 0 || i >= s->model->ntire || !(e[i].ode.state.load > 0.0))
    return false;
  const scOdeTire *t = &e[i].ode;
  dVector3 aw;
  dBodyVectorToWorld(t->wheel, t->axle_body[0], t->axle_body[1],
                     t->axle_body[2], aw);
  double a[3] = {aw[0], aw[1], aw[2]};
  sc_vec3_cross(a, t->normal, forward); // as the law's l (sc_ode_tire_apply)
  memcpy(contact, t->contact, 3 * sizeof *contact);
  memcpy(normal, t->normal, 3 * sizeof *normal);
  return sc_vec3_unit(forward);
}
