// sidcar:bushing at run time: the 6-DOF SID bushing (sidcar/ode_sid.h)
// between the bodies of link1 and link2.
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  scOdeBushing *e = scs_kind_array(data, m->nbushing, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->nbushing; ++i) {
    const scBushing *bu = &m->bushing[i];
    scBushingDef def;
    memset(&def, 0, sizeof def);
    def.body1 = sc_sim_link_body(s, bu->link1);
    def.body2 = sc_sim_link_body(s, bu->link2);
    if (def.body1 == def.body2) {
      sc_error_set(err, "%s:%d: bushing '%s' joins links of one rigid body",
                   m->path, bu->line, bu->name);
      return false;
    }
    if (!def.body2) { // keep the moving body second
      sc_error_set(err, "%s:%d: bushing '%s': link2 '%s' is fixed to the "
                        "world; put the moving link second", m->path,
                   bu->line, bu->name, m->link[bu->link2].name);
      return false;
    }
    // Frame 1 in body1's frame, or in the world for a fixed link1.
    scPose f1 = bu->frame1;
    if (bu->link1 >= 0) {
      scPose base = def.body1 ? s->link_in_body[bu->link1]
                              : s->link_zero[bu->link1];
      f1 = sc_pose_mul(&base, &bu->frame1);
    }
    scPose f2 = sc_pose_mul(&s->link_in_body[bu->link2], &bu->frame2);
    memcpy(def.pos1, f1.p, sizeof def.pos1);
    memcpy(def.quat1, f1.q, sizeof def.quat1);
    memcpy(def.pos2, f2.p, sizeof def.pos2);
    memcpy(def.quat2, f2.q, sizeof def.quat2);
    for (int c = 0; c < 6; ++c) def.channel[c] = &bu->channel[c];
    if (!sc_ode_bushing_init(&e[i], &def, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: bushing '%s'", m->path, bu->line,
               bu->name);
      sc_error_prefix(err, where);
      return false;
    }
    if (!scs_registered(sc_force_registry_add_bushing(s->forces, bu->name,
                                                      &e[i]), err))
      return false;
  }
  return true;
}

// SID states at the static deflection; the channels show the static
// values (a zero-length look at the state).
static void settled(scSim *s, void *data) {
  scOdeBushing *e = data;
  for (int i = 0; i < s->model->nbushing; ++i) {
    sc_ode_bushing_settle(&e[i]);
    double x[6], v[6];
    sc_ode_bushing_deflection(&e[i], x, v);
    for (int c = 0; c < 6; ++c) {
      scChannel *ch = &e[i].channel[c];
      ch->x = x[c];
      ch->v = 0.0;
      ch->spring = sc_curve_force(&e[i].def.channel[c]->curve, x[c]);
      ch->damping = 0.0;
      ch->total = ch->spring;
    }
  }
}

const scSimKind sc_kind_bushing = {.name = "bushing", .build = build,
                                   .settled = settled, .destroy = scs_kind_free};

const scOdeBushing *sc_sim_bushing(const scSim *s, int i) {
  const scOdeBushing *e = sc_sim_kind_data(s, &sc_kind_bushing);
  return (e && i >= 0 && i < s->model->nbushing) ? &e[i] : NULL;
}
