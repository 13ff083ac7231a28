// sidcar:damper at run time: the ODE damper (sidcar/damper.h) on the
// joint's hinge or slider, its rate and force recorded.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sidcar/damper.h"
#include "sidcar/alloc.h"
#include "sim_internal.h"

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  scOdeDamper *all = scs_kind_array(data, m->ndamper, sizeof *all, err);
  if (!all) return false;
  for (int i = 0; i < m->ndamper; ++i) {
    const scDamper *d = &m->damper[i];
    scOdeDamper *e = &all[i];
    const char *jn = m->joint[d->joint].name;
    dJointID id = s->joint_id[d->joint];
    if (!id) {
      sc_error_set(err, "%s:%d: sidcar:damper '%s': joint '%s' is not "
                   "simulated as a hinge or slider (a drive?)", m->path,
                   d->line, d->name, jn);
      return false;
    }
    if (!sc_ode_damper_init(e, id, &d->curve, err)) {
      char where[512];
      snprintf(where, sizeof where, "%s:%d: sidcar:damper '%s'", m->path,
               d->line, d->name);
      sc_error_prefix(err, where);
      return false;
    }
    // Explicit damping: the rate flips and grows each step beyond this.
    double limit = sc_ode_damper_dt_limit(e);
    if (!(s->opt.dt < limit)) {
      sc_error_set(err, "%s:%d: sidcar:damper '%s': the curve's steepest "
                   "slope %g with dt = %g s on %g %s (joint '%s''s bodies) "
                   "gives c dt / m = %.3g >= 2: the explicit damper is "
                   "unstable; take dt < %.3g s", m->path, d->line, d->name,
                   sc_damper_curve_max_slope(&d->curve), s->opt.dt,
                   sc_ode_damper_mass(e), e->slider ? "kg" : "kg m^2", jn,
                   2.0 * s->opt.dt / limit, limit);
      return false;
    }
    if (!scs_registered(sc_force_registry_add_damper(s->forces, d->name, e),
                        err))
      return false;
    char rate[160], force[160];
    snprintf(rate, sizeof rate, "%.100s.rate[%s]", d->name,
             e->slider ? "m/s" : "rad/s");
    snprintf(force, sizeof force, "%.100s.force[%s]", d->name,
             e->slider ? "N" : "N*m");
    if (!sc_sim_add_probe(s, rate, &e->rate, err) ||
        !sc_sim_add_probe(s, force, &e->force, err))
      return false;
  }
  return true;
}

// The run state (sidcar/sim_state.h): the curve's search start and the
// last rate and force.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  scOdeDamper *e = data;
  for (int i = 0; i < s->model->ndamper; ++i) {
    SC_STATE_PUT(w, e[i].hint);
    SC_STATE_PUT(w, e[i].rate);
    SC_STATE_PUT(w, e[i].force);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  scOdeDamper *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->ndamper; ++i)
    ok = ok && SC_STATE_GET(r, e[i].hint) && SC_STATE_GET(r, e[i].rate) &&
         SC_STATE_GET(r, e[i].force);
  return ok;
}

const scSimKind sc_kind_damper = {.name = "damper", .build = build,
                                  .destroy = scs_kind_free,
    .save = save_state, .load = load_state};
