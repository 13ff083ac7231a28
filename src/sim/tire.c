// sidcar:tire at run time: the ODE face of the tire (sidcar/tire.h) on the
// wheel hinge's child body, rolling on the run's ground plane (the plane of
// --ground / --slope: through the origin, normal (-sin a, 0, cos a); no
// collision geom is involved). Law and conventions: docs/tire.md.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

struct TireElement {
  scOdeTire ode;
};

static void tire_apply(void *element, double dt) {
  TireElement *t = element;
  sc_ode_tire_apply(&t->ode, dt);
}

bool scs_build_tires(scSim *s, scError *err) {
  const scModel *m = s->model;
  if (m->ntire == 0) return true;
  s->tire = calloc((size_t)m->ntire, sizeof *s->tire);
  if (!s->tire) {
    sc_error_set(err, "out of memory");
    return false;
  }
  double a = s->opt.slope_rad;
  const double normal[3] = {-sin(a), 0.0, cos(a)};
  for (int i = 0; i < m->ntire; ++i) {
    const scTire *d = &m->tire[i];
    const scJoint *jt = &m->joint[d->joint];
    dBodyID wheel = scs_link_body(s, jt->child);
    if (!wheel) {
      sc_error_set(err, "%s:%d: tire '%s': the wheel of joint '%s' is not a "
                        "moving body", m->path, d->line, d->name, jt->name);
      return false;
    }
    // The joint axis is given in the child link frame.
    double axle[3];
    sc_quat_rotate(s->link_in_body[jt->child].q, jt->axis, axle);
    const char *why = "";
    if (!sc_ode_tire_init(&s->tire[i].ode, wheel, axle, normal, 0.0,
                          &d->params, &why)) {
      sc_error_set(err, "%s:%d: tire '%s': %s", m->path, d->line, d->name,
                   why);
      return false;
    }
    sc_force_registry_add(s->forces, d->name, tire_apply, &s->tire[i], NULL,
                          0, NULL, NULL);
    const scTireState *st = &s->tire[i].ode.state;
    static const char *const what[] = {"load[N]",     "slip_ratio[-]",
                                       "slip_angle[rad]", "fx[N]",
                                       "fy[N]",       "speed[m/s]"};
    const double *src[] = {&st->load, &st->kappa, &st->alpha,
                           &st->fx,   &st->fy,    &st->vx};
    for (int k = 0; k < 6; ++k) {
      char name[128];
      snprintf(name, sizeof name, "%.80s.%s", d->name, what[k]);
      if (!scs_add_probe(s, name, src[k])) {
        sc_error_set(err, "out of memory");
        return false;
      }
    }
  }
  return true;
}

void scs_free_tires(scSim *s) {
  free(s->tire);
  s->tire = NULL;
}

const scTireState *sc_sim_tire_state(const scSim *s, int i) {
  if (!s->tire || i < 0 || i >= s->model->ntire) return NULL;
  return &s->tire[i].ode.state;
}

int sc_sim_tire_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->ntire; ++i)
    if (strcmp(s->model->tire[i].name, name) == 0) return i;
  return -1;
}
