// What every kind's build and step uses (sidcar/sim_kind.h): the ODE
// bodies and joints of the model, poses, force callbacks, probes and the
// input vector. No kind's details: those live in the kinds' files.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

void scs_pose_to_ode(const scPose *p, dBodyID b) {
  dBodySetPosition(b, p->p[0], p->p[1], p->p[2]);
  dQuaternion q = {p->q[0], p->q[1], p->q[2], p->q[3]};
  dBodySetQuaternion(b, q);
}

void scs_body_com(const scSim *s, int b, double pos[3], double vel[3]) {
  dBodyID id = s->body[b];
  const dReal *p = dBodyGetPosition(id), *v = dBodyGetLinearVel(id);
  const dReal *w = dBodyGetAngularVel(id);
  const double *d = s->com_shift[b];
  dVector3 dw;
  dBodyVectorToWorld(id, -d[0], -d[1], -d[2], dw);
  double wx[3] = {w[1] * dw[2] - w[2] * dw[1], w[2] * dw[0] - w[0] * dw[2],
                  w[0] * dw[1] - w[1] * dw[0]};
  for (int i = 0; i < 3; ++i) {
    if (pos) pos[i] = p[i] + dw[i];
    if (vel) vel[i] = v[i] + wx[i];
  }
}

void scs_set_body_motion(scSim *s, int b, const double w[3],
                         const double v0[3]) {
  dBodyID id = s->body[b];
  const dReal *c = dBodyGetPosition(id);
  double v[3] = {v0[0] + w[1] * c[2] - w[2] * c[1],
                 v0[1] + w[2] * c[0] - w[0] * c[2],
                 v0[2] + w[0] * c[1] - w[1] * c[0]};
  dBodySetAngularVel(id, w[0], w[1], w[2]);
  dBodySetLinearVel(id, v[0], v[1], v[2]);
  double own[3]; // what update_accelerations reads (sim.c)
  scs_body_com(s, b, NULL, own);
  for (int k = 0; k < s->opt.accel_steps; ++k)
    memcpy(s->vel_prev[(size_t)b * s->opt.accel_steps + k], own, sizeof own);
}

scPose scs_pose_from_ode(dBodyID b) {
  scPose p;
  const dReal *pos = dBodyGetPosition(b);
  const dReal *q = dBodyGetQuaternion(b);
  for (int i = 0; i < 3; ++i) p.p[i] = pos[i];
  for (int i = 0; i < 4; ++i) p.q[i] = q[i];
  return p;
}

// The root link's zero pose shifted by the COM; for the world body,
// identity (its root link's zero pose).
scPose scs_body_zero_pose(const scSim *s, int b) {
  const scBody *body = &s->model->body[b];
  scPose com = sc_pose_identity();
  for (int i = 0; i < 3; ++i) com.p[i] = body->com[i];
  return sc_pose_mul(&s->link_zero[body->root_link], &com);
}

scPose scs_link_world(const scSim *s, int l) {
  int b = s->model->link[l].body;
  if (!s->body[b]) return s->link_zero[l];
  scPose bp = scs_pose_from_ode(s->body[b]);
  return sc_pose_mul(&bp, &s->link_in_body[l]);
}

void scs_joint_line(const scSim *s, int joint, double p[3], double a[3]) {
  const scJoint *jt = &s->model->joint[joint];
  dJointID id = s->joint_id[joint];
  if (id && dJointGetType(id) == dJointTypeHinge) {
    dVector3 pp, aa;
    dJointGetHingeAnchor(id, pp);
    dJointGetHingeAxis(id, aa);
    for (int i = 0; i < 3; ++i) p[i] = pp[i], a[i] = aa[i];
    return;
  }
  if (id && dJointGetType(id) == dJointTypeSlider) { // its axis now, through
    dVector3 aa;                                      // the child link
    dJointGetSliderAxis(id, aa);
    scPose c = scs_link_world(s, jt->child);
    for (int i = 0; i < 3; ++i) p[i] = c.p[i], a[i] = aa[i];
    return;
  }
  // A driven joint has no ODE joint: its line at the zero configuration
  // (a drive's parent does not move).
  const scPose *cw = &s->link_zero[jt->child];
  sc_quat_rotate(cw->q, jt->axis, a);
  for (int i = 0; i < 3; ++i) p[i] = cw->p[i];
}

dWorldID sc_sim_world(const scSim *s) { return s->world; }
dJointGroupID sc_sim_joint_group(const scSim *s) { return s->joints; }
const scSimOptions *sc_sim_options(const scSim *s) { return &s->opt; }
bool sc_sim_settling(const scSim *s) { return s->settling; }

dBodyID sc_sim_link_body(const scSim *s, int link) {
  return link < 0 ? 0 : s->body[s->model->link[link].body];
}

dJointID sc_sim_joint(const scSim *s, int joint) {
  return (joint >= 0 && joint < s->model->njoint) ? s->joint_id[joint] : 0;
}

scPose sc_sim_link_in_body(const scSim *s, int link) {
  return s->link_in_body[link];
}

scPose sc_sim_link_zero(const scSim *s, int link) {
  return s->link_zero[link];
}

void scs_restart_kinds(scSim *s) {
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind->restart) s->kind[k].kind->restart(s, s->kind[k].data);
}

void *sc_sim_kind_data(const scSim *s, const scSimKind *kind) {
  for (int k = 0; k < s->nkind; ++k)
    if (s->kind[k].kind == kind) return s->kind[k].data;
  return NULL;
}

bool sc_sim_add_force(scSim *s, const char *name, scForceFn fn, void *element,
                      const scChannel *channels, int nchannel,
                      const char *const *channel_names,
                      const scChannelKind *kinds, scError *err) {
  if (sc_force_registry_add(s->forces, name, fn, element, channels, nchannel,
                            channel_names, kinds) >= 0)
    return true;
  sc_error_set(err, "out of memory");
  return false;
}

void *scs_kind_array(void **data, int n, size_t size, scError *err) {
  void *a = sc_calloc((size_t)n, size);
  *data = a;
  if (!a) sc_error_set(err, "out of memory");
  return a;
}

void scs_kind_free(scSim *s, void *data) {
  (void)s;
  free(data);
}

bool scs_registered(int registry_index, scError *err) {
  if (registry_index >= 0) return true;
  sc_error_set(err, "out of memory");
  return false;
}

bool sc_sim_add_probe(scSim *s, const char *name, const double *src,
                      scError *err) {
  if (s->nprobe == s->probe_cap) {
    int nc = s->probe_cap ? 2 * s->probe_cap : 16;
    Probe *p = sc_realloc(s->probe, (size_t)nc, sizeof *p);
    if (!p) {
      sc_error_set(err, "out of memory");
      return false;
    }
    s->probe = p;
    s->probe_cap = nc;
  }
  Probe *p = &s->probe[s->nprobe++];
  snprintf(p->name, sizeof p->name, "%s", name);
  p->src = src;
  return true;
}

bool sc_sim_add_probes(scSim *s, const char *element, const char *const what[],
                       const double *const src[], int n, scError *err) {
  for (int k = 0; k < n; ++k) {
    char name[128];
    snprintf(name, sizeof name, "%.80s.%s", element, what[k]);
    if (!sc_sim_add_probe(s, name, src[k], err)) return false;
  }
  return true;
}

int sc_sim_probe_count(const scSim *s) { return s->nprobe; }
const char *sc_sim_probe_name(const scSim *s, int i) {
  return (i >= 0 && i < s->nprobe) ? s->probe[i].name : NULL;
}
const double *sc_sim_probe_source(const scSim *s, int i) {
  return (i >= 0 && i < s->nprobe) ? s->probe[i].src : NULL;
}

// --- the input vector -------------------------------------------------------

// A slot's definition names its own copies of the strings.
static void point_names(InputSlot *sl) {
  bool alias = sl->def.alias != NULL;
  sl->def.name = sl->name;
  sl->def.alias = alias ? sl->alias : NULL;
  sl->def.unit = sl->unit;
}

static bool grow_inputs(scSim *s) {
  if (s->ninput < s->input_cap) return true;
  int nc = s->input_cap ? 2 * s->input_cap : 32;
  double *v = sc_realloc(s->input, (size_t)nc, sizeof *v);
  if (!v) return false;
  s->input = v;
  InputSlot *sl = sc_realloc(s->input_slot, (size_t)nc, sizeof *sl);
  if (!sl) return false;
  s->input_slot = sl;
  s->input_cap = nc;
  // The definitions' names point into their slots, which moved.
  for (int i = 0; i < s->ninput; ++i) point_names(&sl[i]);
  return true;
}

static int push_input(scSim *s, const scSimInputDef *def, const char *name,
                      scError *err) {
  if (sc_sim_input_id(s, name) >= 0 ||
      (def->alias && sc_sim_input_id(s, def->alias) >= 0)) {
    sc_error_set(err, "input '%s' is declared twice (two elements of one "
                      "name?)", name);
    return -1;
  }
  if (!grow_inputs(s)) {
    sc_error_set(err, "out of memory");
    return -1;
  }
  InputSlot *sl = &s->input_slot[s->ninput];
  memset(sl, 0, sizeof *sl);
  sl->def = *def;
  snprintf(sl->name, sizeof sl->name, "%s", name);
  snprintf(sl->alias, sizeof sl->alias, "%s", def->alias ? def->alias : "");
  snprintf(sl->unit, sizeof sl->unit, "%s", def->unit ? def->unit : "-");
  point_names(sl);
  s->input[s->ninput] = def->start;
  return s->ninput++;
}

int sc_sim_add_input(scSim *s, const scSimInputDef *def, scError *err) {
  if (!def->name || !def->name[0] || !(def->lo <= def->hi) ||
      !(def->start >= def->lo && def->start <= def->hi)) {
    sc_error_set(err, "input '%s': a bad definition (empty name, or a "
                      "start value outside lo..hi)",
                 def->name ? def->name : "");
    return -1;
  }
  int id = push_input(s, def, def->name, err);
  if (id < 0 || !def->with_rate) return id;
  char rate_name[160], rate_unit[40];
  snprintf(rate_name, sizeof rate_name, "%s.rate", def->name);
  snprintf(rate_unit, sizeof rate_unit, "%s/s", def->unit ? def->unit : "-");
  scSimInputDef rate = {.name = rate_name, .unit = rate_unit,
                        .lo = -HUGE_VAL, .hi = HUGE_VAL};
  return push_input(s, &rate, rate_name, err) < 0 ? -1 : id;
}

int sc_sim_input_count(const scSim *s) { return s->ninput; }

int sc_sim_input_id(const scSim *s, const char *name) {
  for (int i = 0; i < s->ninput; ++i)
    if (strcmp(s->input_slot[i].name, name) == 0 ||
        (s->input_slot[i].def.alias &&
         strcmp(s->input_slot[i].alias, name) == 0))
      return i;
  return -1;
}

const scSimInputDef *sc_sim_input_def(const scSim *s, int id) {
  return (id >= 0 && id < s->ninput) ? &s->input_slot[id].def : NULL;
}

bool sc_sim_input_listed(const scSimInputDef *d) {
  size_t n = strlen(d->name);
  return strncmp(d->name, "torque.", 7) != 0 &&
         strncmp(d->name, "force.", 6) != 0 &&
         !(n > 5 && strcmp(d->name + n - 5, ".rate") == 0);
}

bool sc_sim_set_input(scSim *s, int id, double v) {
  if (id < 0 || id >= s->ninput || !isfinite(v)) return false;
  const scSimInputDef *d = &s->input_slot[id].def;
  double want = d->whole ? round(v) : v, set = want;
  if (set < d->lo) set = d->lo;
  if (set > d->hi) set = d->hi;
  s->input[id] = set;
  if (d->changed) d->changed(d->element, set);
  return set == want;
}

double sc_sim_input_value(const scSim *s, int id) {
  return (id >= 0 && id < s->ninput) ? s->input[id] : 0.0;
}
