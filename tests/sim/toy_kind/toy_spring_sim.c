// The toy kind's sim file: builds each sidcar:toy_spring of the model on
// its ODE hinge, with an input, a force callback and a probe.
#include <stdlib.h>

#include "toy_spring.h"

typedef struct ToySpring {
  const scSim *sim;
  const ToySpringDef *def;
  dJointID hinge;
  int zero_in;    // input id
  double torque;  // applied in the last step [N m] (recorded)
} ToySpring;

static void apply(void *element, double dt) {
  (void)dt;
  ToySpring *t = element;
  double zero = sc_sim_input_value(t->sim, t->zero_in);
  t->torque = -t->def->k * (dJointGetHingeAngle(t->hinge) - zero);
  dJointAddHingeTorque(t->hinge, t->torque);
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = sc_sim_model(s);
  int n = sc_model_ext_count(m, "sidcar:toy_spring");
  ToySpring *e = calloc((size_t)n + 1, sizeof *e);
  *data = e;
  if (!e) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < n; ++i) {
    ToySpring *t = &e[i];
    t->sim = s;
    t->def = sc_model_ext_data(m, "sidcar:toy_spring", i);
    t->hinge = sc_sim_joint(s, t->def->joint);
    if (!t->hinge || dJointGetType(t->hinge) != dJointTypeHinge) {
      sc_error_set(err, "%s: toy_spring '%s': joint '%s' is not a simulated "
                   "hinge", m->path, t->def->name, m->joint[t->def->joint].name);
      return false;
    }
    char name[128];
    snprintf(name, sizeof name, "toy_spring.%.60s.zero", t->def->name);
    scSimInputDef in = {.name = name, .unit = "rad", .lo = -3.0, .hi = 3.0};
    if ((t->zero_in = sc_sim_add_input(s, &in, err)) < 0) return false;
    if (!sc_sim_add_force(s, t->def->name, apply, t, NULL, 0, NULL, NULL, err))
      return false;
    snprintf(name, sizeof name, "%.60s.torque[N*m]", t->def->name);
    if (!sc_sim_add_probe(s, name, &t->torque, err)) return false;
  }
  return true;
}

static void destroy(scSim *s, void *data) {
  (void)s;
  free(data);
}

const scSimKind toy_spring_kind = {.name = "toy_spring", .build = build,
                                   .destroy = destroy};
