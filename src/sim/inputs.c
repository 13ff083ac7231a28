// A run's prescribed inputs (sidcar/sim_inputs.h): a scenario's tables
// bound to the sim's input vector by name, once; the shaker and the
// external torque signals; all set before each step.
#include "sidcar/sim_inputs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"

// One scenario table feeding one input (and its rate, for a drive).
typedef struct Binding {
  int id, rate_id;  // rate_id -1: none
  const scScenarioInput *in;
} Binding;

struct scSimInputs {
  const scSim *sim;
  Binding *bind;
  int nbind;
  const scScenarioInput **spin; // spin.<joint>
  int *spin_joint;
  int nspin;
  int shake_id;         // shaker: input id of drive.<joint>, -1 none
  scSignal shake;
  int torque_link;      // -1 none
  double torque_axis[3];
  scSignal torque;
};

// Checks every point of `in` against input `id`'s range.
static bool check_range(const scSim *s, int id, const scScenario *sc,
                        const scScenarioInput *in, scError *err) {
  const scSimInputDef *d = sc_sim_input_def(s, id);
  for (size_t k = 0; k < in->n; ++k) {
    double v = in->v[k];
    if (d->whole && v != floor(v)) {
      sc_error_set(err, "%s:%d: input '%s': %g (at t = %g s) is not a whole "
                        "number (%g to %g)", sc->path, in->line, in->name, v,
                   in->t[k], d->lo, d->hi);
      return false;
    }
    if (!(v >= d->lo && v <= d->hi)) {
      sc_error_set(err, "%s:%d: input '%s': %g %s (at t = %g s) is outside "
                        "its range %g to %g", sc->path, in->line, in->name,
                   v, d->unit, in->t[k], d->lo, d->hi);
      return false;
    }
  }
  return true;
}

// The inputs the sim takes, for the message on a name that matches none:
// the names, the torque.<link> ones and rates summarised.
static void list_inputs(const scSim *s, char *out, size_t cap) {
  size_t used = 0;
  out[0] = 0;
  for (int i = 0; i < sc_sim_input_count(s) && used + 1 < cap; ++i) {
    const scSimInputDef *d = sc_sim_input_def(s, i);
    if (!sc_sim_input_listed(d)) continue;
    used += (size_t)snprintf(out + used, cap - used, "%s, ", d->name);
  }
  if (used < cap) // `brake` only where it binds (a sidcar:brake)
    snprintf(out + used, cap - used, "%s%s",
             sc_sim_model(s)->nbrake > 0 ? "brake, " : "",
             "torque.<link>.x|y|z, force.<link>.x|y|z, spin.<joint>");
}

// Binds input id to the table `in`; an input the scenario gives twice,
// by two of its names ("starter" and "engine.starter"), is an error (the
// later would win in silence): false with err set. `brake` is bound
// first and a brake.<name> overrides it.
static bool bind(scSimInputs *x, int id, const scScenario *sc,
                 const scScenarioInput *in, scError *err) {
  for (int k = 0; k < x->nbind; ++k) {
    if (x->bind[k].id != id) continue;
    const scScenarioInput *was = x->bind[k].in;
    if (strcmp(was->name, "brake") != 0) {
      sc_error_set(err, "%s:%d: input '%s' is input '%s' again (line %d): "
                        "give it once", sc->path, in->line, in->name,
                   was->name, was->line);
      return false;
    }
    x->bind[k].in = in; // brake.<name> after `brake`: the later one
    return true;
  }
  Binding *b = sc_realloc(x->bind, (size_t)x->nbind + 1, sizeof *b);
  if (!b) {
    sc_error_set(err, "out of memory");
    return false;
  }
  x->bind = b;
  x->bind[x->nbind++] = (Binding){id, -1, in};
  return true;
}

static bool bind_scenario(scSimInputs *x, scSim *s, const scScenario *sc,
                          scError *err) {
  x->spin = sc_calloc(sc->ninput, sizeof *x->spin);
  x->spin_joint = sc_calloc(sc->ninput, sizeof *x->spin_joint);
  if (!x->spin || !x->spin_joint) {
    sc_error_set(err, "out of memory");
    return false;
  }
  const scModel *m = sc_sim_model(s);
  // `brake` first, so that a brake.<name> overrides it for its brake.
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < sc->ninput; ++i) {
      const scScenarioInput *in = &sc->input[i];
      const char *n = in->name;
      bool all_brakes = strcmp(n, "brake") == 0;
      if (all_brakes != (pass == 0)) continue;
      if (all_brakes) {
        bool any = false;
        for (int k = 0; k < sc_sim_input_count(s); ++k) {
          if (strncmp(sc_sim_input_def(s, k)->name, "brake.", 6) != 0)
            continue;
          if (!check_range(s, k, sc, in, err)) return false;
          if (!bind(x, k, sc, in, err)) return false;
          any = true;
        }
        if (any) continue;
      } else if (strncmp(n, "spin.", 5) == 0) {
        int j = sc_model_joint_index(m, n + 5);
        if (j >= 0) {
          x->spin[x->nspin] = in;
          x->spin_joint[x->nspin++] = j;
          continue;
        }
      } else {
        int id = sc_sim_input_id(s, n);
        if (id >= 0) {
          if (!check_range(s, id, sc, in, err)) return false;
          if (!bind(x, id, sc, in, err)) return false;
          if (sc_sim_input_def(s, id)->with_rate)
            x->bind[x->nbind - 1].rate_id = id + 1;
          continue;
        }
      }
      char known[400];
      list_inputs(s, known, sizeof known);
      sc_error_set(err, "%s:%d: input '%s' does not match this model (it "
                        "takes %s)", sc->path, in->line, n, known);
      return false;
    }
  }
  return true;
}

scSimInputs *sc_sim_inputs_create(scSim *s, const scScenario *sc,
                                  scError *err) {
  scSimInputs *x = sc_calloc(1, sizeof *x);
  if (!x) {
    sc_error_set(err, "out of memory");
    return NULL;
  }
  x->sim = s;
  x->shake_id = -1;
  x->torque_link = -1;
  if (sc && !bind_scenario(x, s, sc, err)) {
    sc_sim_inputs_free(x);
    return NULL;
  }
  return x;
}

void sc_sim_inputs_free(scSimInputs *in) {
  if (!in) return;
  free(in->bind);
  free(in->spin);
  free(in->spin_joint);
  free(in);
}

void sc_sim_inputs_set_shaker(scSimInputs *in, int drive,
                              const scSignal *position) {
  const scModel *m = sc_sim_model(in->sim);
  in->shake_id = -1;
  if (drive < 0 || drive >= m->ndrive) return;
  char name[160];
  snprintf(name, sizeof name, "drive.%.120s",
           m->joint[m->drive[drive].joint].name);
  in->shake_id = sc_sim_input_id(in->sim, name);
  in->shake = *position;
}

void sc_sim_inputs_set_link_torque(scSimInputs *in, int link,
                                   const double axis[3],
                                   const scSignal *torque) {
  in->torque_link = link;
  memcpy(in->torque_axis, axis, sizeof in->torque_axis);
  in->torque = *torque;
}

void sc_sim_inputs_apply(const scSimInputs *x, scSim *sim, double t) {
  for (int i = 0; i < x->nbind; ++i) {
    const Binding *b = &x->bind[i];
    double rate, v = sc_scenario_value(b->in, t, &rate);
    sc_sim_set_input(sim, b->id, v);
    if (b->rate_id >= 0) sc_sim_set_input(sim, b->rate_id, rate);
  }
  if (x->shake_id >= 0) {
    double rate;
    double pos = sc_signal_value(&x->shake, t, &rate);
    sc_sim_set_input(sim, x->shake_id, pos);
    sc_sim_set_input(sim, x->shake_id + 1, rate);
  }
  if (x->torque_link >= 0) {
    // The axis is given in the link frame: it turns with the link.
    double tq = sc_signal_value(&x->torque, t, NULL);
    scPose lp = sc_sim_link_pose(sim, x->torque_link);
    double axis_w[3];
    sc_quat_rotate(lp.q, x->torque_axis, axis_w);
    for (int i = 0; i < 3; ++i) axis_w[i] *= tq;
    sc_sim_add_link_torque(sim, x->torque_link, axis_w);
  }
}

bool sc_sim_inputs_spin(const scSimInputs *in, scSim *s, scError *err) {
  for (int i = 0; i < in->nspin; ++i)
    if (!sc_sim_spin(s, in->spin_joint[i],
                     sc_scenario_value(in->spin[i], 0.0, NULL), err))
      return false;
  return true;
}
