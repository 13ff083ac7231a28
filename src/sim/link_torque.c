// External loads on links: the inputs torque.<link>.x|y|z [N m] and
// force.<link>.x|y|z [N], in the link's frame (they turn with it: an
// engine's reaction on its block), the force at the link's centre of mass
// (so it turns nothing: with the torque it makes any wrench, a modal pulse
// among them), and what sc_sim_add_link_torque added in world axes for the
// next step. They act after every force element (the last force callback
// of the table).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

typedef struct LinkTorques {
  scSim *sim;
  int *input0;      // nlink: id of torque.<link>.x (y, z follow, then
                    // force.<link>.x, y, z), -1 for a link of the world
  double (*sum)[3]; // nbody: the step's torque on each body [N m]
} LinkTorques;

// force.<link> on link l (link axes, at its centre of mass), if any.
static void apply_force(scSim *s, const int id, int l) {
  const double local[3] = {scs_input(s, id), scs_input(s, id + 1),
                           scs_input(s, id + 2)};
  if (local[0] == 0.0 && local[1] == 0.0 && local[2] == 0.0) return;
  const scLink *link = &s->model->link[l];
  scPose lp = scs_link_world(s, l);
  double f[3], com[3];
  sc_quat_rotate(lp.q, local, f);
  sc_quat_rotate(lp.q, link->inertial.p, com);
  for (int i = 0; i < 3; ++i) com[i] += lp.p[i];
  dBodyAddForceAtPos(s->body[link->body], f[0], f[1], f[2], com[0], com[1],
                     com[2]);
}

static void apply(void *element, double dt) {
  (void)dt;
  LinkTorques *k = element;
  scSim *s = k->sim;
  const scModel *m = s->model;
  // Per body: what sc_sim_add_link_torque added, then each link's input
  // (links in model order).
  memcpy(k->sum, s->ext_torque, (size_t)m->nbody * sizeof *k->sum);
  for (int l = 0; l < m->nlink; ++l) {
    if (k->input0[l] < 0) continue;
    apply_force(s, k->input0[l] + 3, l);
    const double local[3] = {scs_input(s, k->input0[l]),
                             scs_input(s, k->input0[l] + 1),
                             scs_input(s, k->input0[l] + 2)};
    if (local[0] == 0.0 && local[1] == 0.0 && local[2] == 0.0) continue;
    scPose lp = scs_link_world(s, l);
    double w[3];
    sc_quat_rotate(lp.q, local, w);
    double *t = k->sum[m->link[l].body];
    for (int i = 0; i < 3; ++i) t[i] += w[i];
  }
  for (int b = 0; b < m->nbody; ++b) {
    const double *t = k->sum[b];
    if (s->body[b] && (t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0))
      dBodyAddTorque(s->body[b], t[0], t[1], t[2]);
  }
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  LinkTorques *k = sc_calloc(1, sizeof *k);
  *data = k;
  if (k) k->input0 = sc_calloc((size_t)m->nlink, sizeof(int));
  if (k && k->input0) k->sum = sc_calloc((size_t)m->nbody, sizeof *k->sum);
  if (!k || !k->input0 || !k->sum) {
    sc_error_set(err, "out of memory");
    return false;
  }
  k->sim = s;
  for (int l = 0; l < m->nlink; ++l) {
    k->input0[l] = -1;
    if (!sc_sim_link_body(s, l)) continue;
    for (int a = 0; a < 6; ++a) { // torque x, y, z, then force x, y, z
      char name[160];
      snprintf(name, sizeof name, "%s.%.120s.%c", a < 3 ? "torque" : "force",
               m->link[l].name, 'x' + a % 3);
      scSimInputDef def = {.name = name, .unit = a < 3 ? "N*m" : "N",
                           .lo = -HUGE_VAL, .hi = HUGE_VAL};
      int id = sc_sim_add_input(s, &def, err);
      if (id < 0) return false;
      if (a == 0) k->input0[l] = id;
    }
  }
  return sc_sim_add_force(s, "link_torque", apply, k, NULL, 0, NULL, NULL,
                          err);
}

static void destroy(scSim *s, void *data) {
  (void)s;
  LinkTorques *k = data;
  if (!k) return;
  free(k->input0);
  free(k->sum);
  free(k);
}

// The run state (sidcar/sim_state.h): the last step's torque on each body.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  LinkTorques *k = data;
  sc_state_put(w, k->sum, (size_t)s->model->nbody * sizeof *k->sum);
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  LinkTorques *k = data;
  return sc_state_get(r, k->sum, (size_t)s->model->nbody * sizeof *k->sum);
}

const scSimKind sc_kind_link_torque = {.name = "link torque", .build = build,
                                       .destroy = destroy,
    .save = save_state, .load = load_state};

void sc_sim_add_link_torque(scSim *s, int link, const double torque[3]) {
  if (!sc_sim_link_body(s, link)) return;
  double *t = s->ext_torque[s->model->link[link].body];
  for (int i = 0; i < 3; ++i) t[i] += torque[i];
}
