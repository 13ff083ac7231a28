// sidcar:crank_torque at run time: the mean torque (the run's input
// crank_torque.<name>) and the 2nd order of an inline 4-cylinder engine on
// the crank hinge (scCrankTorque in model.h; derivation in
// docs/driveline.md).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct CrankTorque {
  const scSim *sim;
  const scCrankTorque *def;
  dJointID joint;     // the crank hinge
  int mean_in;        // input id of the mean torque [N m]
  double mean;        // [N m], applied in the last step (recorded)
  double raw_last;    // hinge angle at the last read [rad]
  double angle;       // continuous crank angle [rad]
  double rpm;         // crank rate [rpm]
  double torque;      // applied in the last step [N m]
} CrankTorque;

static void apply(void *element, double dt) {
  (void)dt;
  CrankTorque *c = element;
  const scCrankTorque *d = c->def;
  c->mean = scs_input(c->sim, c->mean_in);
  double raw = dJointGetHingeAngle(c->joint);
  double step = raw - c->raw_last;
  step -= 2.0 * M_PI * floor((step + M_PI) / (2.0 * M_PI));
  c->angle += step;
  c->raw_last = raw;
  double w = dJointGetHingeAngleRate(c->joint);
  c->rpm = w * 30.0 / M_PI;
  double r = d->crank_radius;
  double amp2 = d->gas_order2 * c->mean - 2.0 * d->osc_mass * r * r * w * w;
  c->torque = c->mean + amp2 * sin(2.0 * c->angle);
  dJointAddHingeTorque(c->joint, c->torque);
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  CrankTorque *e = scs_kind_array(data, m->ncrank_torque, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->ncrank_torque; ++i) {
    const scCrankTorque *d = &m->crank_torque[i];
    CrankTorque *c = &e[i];
    c->sim = s;
    c->def = d;
    c->joint = s->joint_id[d->joint];
    if (!c->joint || dJointGetType(c->joint) != dJointTypeHinge) {
      sc_error_set(err, "%s:%d: crank_torque '%s': joint '%s' is not "
                        "simulated as a hinge", m->path, d->line, d->name,
                   m->joint[d->joint].name);
      return false;
    }
    c->raw_last = dJointGetHingeAngle(c->joint);
    c->angle = c->raw_last;
    char in[160];
    snprintf(in, sizeof in, "crank_torque.%.120s", d->name);
    scSimInputDef def = {.name = in, .unit = "N*m", .lo = -HUGE_VAL,
                         .hi = HUGE_VAL};
    if ((c->mean_in = sc_sim_add_input(s, &def, err)) < 0 ||
        !sc_sim_add_force(s, d->name, apply, c, NULL, 0, NULL, NULL, err))
      return false;
    static const char *const what[] = {"angle[rad]", "speed[rpm]",
                                       "mean[N*m]", "torque[N*m]"};
    const double *src[] = {&c->angle, &c->rpm, &c->mean, &c->torque};
    if (!sc_sim_add_probes(s, d->name, what, src, 4, err)) return false;
  }
  return true;
}

// The recorded speed, for a row taken before the next step.
static void restart(scSim *s, void *data) {
  CrankTorque *e = data;
  for (int i = 0; i < s->model->ncrank_torque; ++i)
    e[i].rpm = dJointGetHingeAngleRate(e[i].joint) * 30.0 / M_PI;
}

// The run state (sidcar/sim_state.h): the continuous crank angle and what
// the last step applied.
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  CrankTorque *e = data;
  for (int i = 0; i < s->model->ncrank_torque; ++i) {
    SC_STATE_PUT(w, e[i].mean);
    SC_STATE_PUT(w, e[i].raw_last);
    SC_STATE_PUT(w, e[i].angle);
    SC_STATE_PUT(w, e[i].rpm);
    SC_STATE_PUT(w, e[i].torque);
  }
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  CrankTorque *e = data;
  bool ok = true;
  for (int i = 0; i < s->model->ncrank_torque; ++i)
    ok = ok && SC_STATE_GET(r, e[i].mean) && SC_STATE_GET(r, e[i].raw_last) &&
         SC_STATE_GET(r, e[i].angle) && SC_STATE_GET(r, e[i].rpm) &&
         SC_STATE_GET(r, e[i].torque);
  return ok;
}

const scSimKind sc_kind_crank_torque = {.name = "crank_torque",
                                        .build = build, .restart = restart,
                                        .destroy = scs_kind_free,
    .save = save_state, .load = load_state};
