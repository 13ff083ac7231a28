// sidcar:crank_torque at run time: the mean torque (the run's input) and
// the 2nd order of an inline 4-cylinder engine on the crank hinge
// (scCrankTorque in model.h; derivation in docs/driveline.md).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_internal.h"

static void crank_torque_apply(void *element, double dt) {
  (void)dt;
  CrankTorque *c = element;
  const scCrankTorque *d = c->def;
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

bool scs_build_crank_torques(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->ncrank_torque; ++i) {
    const scCrankTorque *d = &m->crank_torque[i];
    CrankTorque *c = &s->crank[i];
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
    sc_force_registry_add(s->forces, d->name, crank_torque_apply, c, NULL, 0,
                          NULL, NULL);
    static const char *const what[] = {"angle[rad]", "speed[rpm]",
                                       "mean[N*m]", "torque[N*m]"};
    const double *src[] = {&c->angle, &c->rpm, &c->mean, &c->torque};
    if (!scs_add_probes(s, d->name, what, src, 4, err)) return false;
  }
  return true;
}

void sc_sim_set_crank_torque(scSim *s, int i, double mean) {
  if (i >= 0 && i < s->model->ncrank_torque) s->crank[i].mean = mean;
}

int sc_sim_crank_torque_index(const scSim *s, const char *name) {
  for (int i = 0; i < s->model->ncrank_torque; ++i)
    if (strcmp(s->model->crank_torque[i].name, name) == 0) return i;
  return -1;
}
