// sidcar:shaft at run time: the ODE half-shaft (sidcar/ode_shaft.h) between
// the bodies of link1 and link2, the joint centres put in the body frames.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

// A point given in link l's frame, in its body's frame (in the world's for
// a link fixed to the world, or l = -1).
static void point_in_body(const scSim *s, int l, const double p[3],
                          double out[3]) {
  scPose f = sc_pose_identity();
  memcpy(f.p, p, sizeof f.p);
  if (l >= 0) {
    scPose base = scs_link_body(s, l) ? s->link_in_body[l] : s->link_zero[l];
    f = sc_pose_mul(&base, &f);
  }
  memcpy(out, f.p, sizeof f.p);
}

bool scs_build_shafts(scSim *s, scError *err) {
  const scModel *m = s->model;
  if (m->nshaft == 0) return true;
  s->shaft = calloc((size_t)m->nshaft, sizeof *s->shaft);
  if (!s->shaft) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nshaft; ++i) {
    const scShaft *d = &m->shaft[i];
    scShaftDef def;
    memset(&def, 0, sizeof def);
    def.body1 = scs_link_body(s, d->link1);
    def.body2 = scs_link_body(s, d->link2);
    if (!def.body2 && def.body1) { // keep the moving body second
      sc_error_set(err, "%s:%d: shaft '%s': link2 '%s' is fixed to the "
                   "world; put the moving link second", m->path, d->line,
                   d->name, m->link[d->link2].name);
      return false;
    }
    point_in_body(s, d->link1, d->point1, def.point1);
    point_in_body(s, d->link2, d->point2, def.point2);
    def.params = &d->params;
    if (!sc_ode_shaft_init(&s->shaft[i], &def, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:shaft '%s'", m->path,
               d->line, d->name);
      sc_error_prefix(err, where);
      return false;
    }
    char name[128];
    snprintf(name, sizeof name, "%.80s.torque[N*m]", d->name);
    bool ok = sc_force_registry_add_shaft(s->forces, d->name,
                                          &s->shaft[i]) >= 0 &&
              scs_add_probe(s, name, &s->shaft[i].channel.total);
    snprintf(name, sizeof name, "%.80s.dissipated[J]", d->name);
    if (!ok || !scs_add_probe(s, name, &s->shaft[i].dissipated)) {
      sc_error_set(err, "out of memory");
      return false;
    }
  }
  return true;
}

void scs_shafts_settle(scSim *s) {
  for (int i = 0; s->shaft && i < s->model->nshaft; ++i)
    sc_ode_shaft_settle(&s->shaft[i]);
}

void scs_shafts_restart(scSim *s) {
  for (int i = 0; s->shaft && i < s->model->nshaft; ++i)
    sc_ode_shaft_restart(&s->shaft[i]);
}

void scs_free_shafts(scSim *s) {
  free(s->shaft);
  s->shaft = NULL;
}

const scOdeShaft *sc_sim_shaft(const scSim *s, int i) {
  return (s->shaft && i >= 0 && i < s->model->nshaft) ? &s->shaft[i] : NULL;
}

int sc_sim_shaft_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->nshaft; ++i)
    if (strcmp(s->model->shaft[i].name, name) == 0) return i;
  return -1;
}
