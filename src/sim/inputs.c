// A run's prescribed inputs (sidcar/sim_inputs.h): a scenario's tables
// bound to the model's elements by name, the shaker and the external
// torque, applied to the sim before each step.
#include "sidcar/sim_inputs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/sim_engine.h"

struct scSimInputs {
  int drive;            // shaker: model drive index, -1 none
  scSignal shake;
  int torque_link;      // -1 none
  double torque_axis[3];
  scSignal torque;
  // From a scenario: one input per drive (or NULL) and per torque.
  const scScenarioInput **drive_input; // ndrive
  int ntorque;
  struct { int link; int axis; const scScenarioInput *in; } torque_in[16];
  // engine inputs (starter, fuel, throttle, governor, fuel_cmd, dyno) of
  // the model's sidcar:engine
  int nengine_in;
  const scScenarioInput *engine_in[16];
  // sidcar:crank_torque means (crank_torque.<name>) and start rates
  // (spin.<joint>, the value at t = 0)
  int ncrank, nspin;
  struct { int i; const scScenarioInput *in; } crank_in[16];
  // sidcar:clutch engagements (clutch.<name>, 0..1)
  int nclutch;
  struct { int i; const scScenarioInput *in; } clutch_in[16];
  // the selected gear (sidcar:gear select="N"; 0 neutral), or NULL
  const scScenarioInput *gear_in;
  // sidcar:brake inputs (0..1): `brake` (i = -1, every brake) first, then
  // brake.<name>, which overrides it for one
  int nbrake;
  struct { int i; const scScenarioInput *in; } brake_in[16];
  struct { int joint; const scScenarioInput *in; } spin_in[16];
  // sidcar:sid zero positions (offset.<name> [m or rad]: steering)
  int noffset;
  struct { int i; const scScenarioInput *in; } offset_in[16];
};

// True when the model has a sidcar:gear with `select` (it takes `gear`).
static bool selectable_gears(const scModel *m) {
  for (int i = 0; i < m->ngear; ++i)
    if (m->gear[i].select) return true;
  return false;
}

// Maps a scenario's inputs to the model: drive.<joint>, torque.<link>.<ax>.
static bool scenario_inputs(const scScenario *sc, const scModel *m,
                            scSimInputs *x, scError *err) {
  for (size_t i = 0; i < sc->ninput; ++i) {
    const scScenarioInput *in = &sc->input[i];
    const char *n = in->name;
    bool known = false;
    if (strncmp(n, "drive.", 6) == 0) {
      for (int d = 0; d < m->ndrive; ++d) {
        if (strcmp(m->joint[m->drive[d].joint].name, n + 6) == 0) {
          x->drive_input[d] = in;
          known = true;
        }
      }
    } else if (strncmp(n, "torque.", 7) == 0) {
      const char *dot = strrchr(n, '.');
      char link[256];
      size_t len = (size_t)(dot - (n + 7));
      if (dot > n + 7 && len < sizeof link && dot[1] >= 'x' && dot[1] <= 'z' &&
          dot[2] == 0) {
        memcpy(link, n + 7, len);
        link[len] = 0;
        int l = sc_model_link_index(m, link);
        if (l >= 0 && x->ntorque < 16) {
          x->torque_in[x->ntorque].link = l;
          x->torque_in[x->ntorque].axis = dot[1] - 'x';
          x->torque_in[x->ntorque].in = in;
          x->ntorque++;
          known = true;
        }
      }
    } else if (strncmp(n, "crank_torque.", 13) == 0) {
      for (int c = 0; c < m->ncrank_torque && x->ncrank < 16; ++c) {
        if (strcmp(m->crank_torque[c].name, n + 13) == 0) {
          x->crank_in[x->ncrank].i = c;
          x->crank_in[x->ncrank++].in = in;
          known = true;
        }
      }
    } else if (strncmp(n, "clutch.", 7) == 0) {
      for (int c = 0; c < m->nclutch && x->nclutch < 16; ++c) {
        if (strcmp(m->clutch[c].name, n + 7) == 0) {
          x->clutch_in[x->nclutch].i = c;
          x->clutch_in[x->nclutch++].in = in;
          known = true;
        }
      }
    } else if (strcmp(n, "brake") == 0 && m->nbrake > 0 && x->nbrake < 16) {
      memmove(&x->brake_in[1], &x->brake_in[0],
              (size_t)x->nbrake * sizeof x->brake_in[0]); // first
      x->brake_in[0].i = -1;
      x->brake_in[0].in = in;
      x->nbrake++;
      known = true;
    } else if (strncmp(n, "brake.", 6) == 0) {
      int b = -1;
      for (int k = 0; k < m->nbrake; ++k)
        if (strcmp(m->brake[k].name, n + 6) == 0) b = k;
      if (b >= 0 && x->nbrake < 16) {
        x->brake_in[x->nbrake].i = b;
        x->brake_in[x->nbrake++].in = in;
        known = true;
      }
    } else if (strncmp(n, "offset.", 7) == 0) {
      for (int k = 0; k < m->nsid && x->noffset < 16; ++k) {
        if (strcmp(m->sid[k].name, n + 7) == 0) {
          x->offset_in[x->noffset].i = k;
          x->offset_in[x->noffset++].in = in;
          known = true;
        }
      }
    } else if (strcmp(n, "gear") == 0 && selectable_gears(m)) {
      for (size_t k = 0; k < in->n; ++k) {
        if (!(in->v[k] >= 0.0 && in->v[k] <= 1000.0) ||
            in->v[k] != floor(in->v[k])) {
          sc_error_set(err, "%s:%d: input 'gear': %g (at t = %g s) is not a "
                            "whole number from 0 (neutral) to 1000",
                       sc->path, in->line, in->v[k], in->t[k]);
          return false;
        }
      }
      x->gear_in = in;
      known = true;
    } else if (strncmp(n, "spin.", 5) == 0) {
      int j = sc_model_joint_index(m, n + 5);
      if (j >= 0 && x->nspin < 16) {
        x->spin_in[x->nspin].joint = j;
        x->spin_in[x->nspin++].in = in;
        known = true;
      }
    } else if (sc_sim_engine_input_known(n) && m->nengine > 0 &&
               x->nengine_in < 16) {
      x->engine_in[x->nengine_in++] = in;
      known = true;
    }
    if (!known) {
      sc_error_set(err, "%s:%d: input '%s' does not match this model (it "
                        "takes drive.<drive joint>, torque.<link>.x|y|z, "
                        "crank_torque.<name>, clutch.<name>, gear, brake, "
                        "brake.<name>, "
                        "spin.<joint>, offset.<sidcar:sid> and, "
                        "with a sidcar:engine, starter, fuel, throttle, "
                        "governor, fuel_cmd, dyno)",
                   sc->path, in->line, n);
      return false;
    }
  }
  return true;
}

scSimInputs *sc_sim_inputs_create(const scModel *m, const scScenario *sc,
                                  scError *err) {
  scSimInputs *x = calloc(1, sizeof *x);
  if (x) x->drive_input = calloc((size_t)m->ndrive + 1, sizeof *x->drive_input);
  if (!x || !x->drive_input) {
    sc_error_set(err, "out of memory");
    sc_sim_inputs_free(x);
    return NULL;
  }
  x->drive = -1;
  x->torque_link = -1;
  if (sc && !scenario_inputs(sc, m, x, err)) {
    sc_sim_inputs_free(x);
    return NULL;
  }
  return x;
}

void sc_sim_inputs_free(scSimInputs *in) {
  if (!in) return;
  free(in->drive_input);
  free(in);
}

void sc_sim_inputs_set_shaker(scSimInputs *in, int drive,
                              const scSignal *position) {
  in->drive = drive;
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
  for (int i = 0; i < x->noffset; ++i)
    sc_sim_set_sid_offset(sim, x->offset_in[i].i,
                          sc_scenario_value(x->offset_in[i].in, t, NULL));
  for (int i = 0; i < x->nclutch; ++i)
    sc_sim_set_clutch(sim, x->clutch_in[i].i,
                      sc_scenario_value(x->clutch_in[i].in, t, NULL));
  if (x->gear_in) // whole numbers between points: the nearest
    sc_sim_set_gear(sim, (int)lround(sc_scenario_value(x->gear_in, t, NULL)));
  for (int i = 0; i < x->nbrake; ++i)
    sc_sim_set_brake(sim, x->brake_in[i].i,
                     sc_scenario_value(x->brake_in[i].in, t, NULL));
  for (int i = 0; i < x->ncrank; ++i)
    sc_sim_set_crank_torque(sim, x->crank_in[i].i,
                            sc_scenario_value(x->crank_in[i].in, t, NULL));
  for (int i = 0; i < x->nengine_in; ++i)
    sc_sim_engine_set(sim, 0, x->engine_in[i]->name,
                      sc_scenario_value(x->engine_in[i], t, NULL));
  const scModel *m = sc_sim_model(sim);
  for (int d = 0; x->drive_input && d < m->ndrive; ++d) {
    if (!x->drive_input[d]) continue;
    double rate, pos = sc_scenario_value(x->drive_input[d], t, &rate);
    sc_sim_set_drive(sim, d, pos, rate);
  }
  for (int i = 0; i < x->ntorque; ++i) {
    double local[3] = {0, 0, 0}, w[3];
    local[x->torque_in[i].axis] = sc_scenario_value(x->torque_in[i].in, t, NULL);
    scPose lp = sc_sim_link_pose(sim, x->torque_in[i].link);
    sc_quat_rotate(lp.q, local, w);
    sc_sim_add_link_torque(sim, x->torque_in[i].link, w);
  }
  if (x->drive >= 0) {
    double rate;
    double pos = sc_signal_value(&x->shake, t, &rate);
    sc_sim_set_drive(sim, x->drive, pos, rate);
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
    if (!sc_sim_spin(s, in->spin_in[i].joint,
                     sc_scenario_value(in->spin_in[i].in, 0.0, NULL), err))
      return false;
  return true;
}
