/// @file sim_inputs.h
/// A run's prescribed inputs, bound to a model and applied to its scSim at
/// each step: a scenario's time tables (docs/scenarios.md) and the
/// command line's shaker and external torque signals. What `sidcar run`
/// uses; a benchmark, a test or an ODE program can run a scenario with it
/// without the CLI:
///
///     scSimInputs *in = sc_sim_inputs_create(model, scenario, &err);
///     ... sc_sim_create, sc_sim_inputs_apply(in, sim, 0.0), sc_sim_settle,
///     sc_sim_inputs_spin(in, sim, &err);
///     for each step: sc_sim_inputs_apply(in, sim, sc_sim_time(sim));
///                    sc_sim_step(sim, &err);
///     sc_sim_inputs_free(in);
#ifndef SIDCAR_SIM_INPUTS_H
#define SIDCAR_SIM_INPUTS_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/excitation.h"
#include "sidcar/model.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scSimInputs scSimInputs;

/// Binds the inputs of scenario `sc` (NULL: none) to model `m`:
/// drive.<drive joint>, torque.<link>.x|y|z, crank_torque.<name>,
/// clutch.<name>, gear (a model with selectable sidcar:gear meshes),
/// brake, brake.<name>, spin.<joint>, offset.<sidcar:sid> and, with a
/// sidcar:engine, starter, fuel, throttle, governor, fuel_cmd, dyno (16 of
/// each kind at most). NULL with "FILE:LINE: input 'NAME' ..." in err for
/// an input that matches nothing in the model or has bad values. The
/// scenario and the model must outlive the result.
scSimInputs *sc_sim_inputs_create(const scModel *m, const scScenario *sc,
                                  scError *err);
void sc_sim_inputs_free(scSimInputs *in);

/// A shaker: drive `drive` (model index) follows `position` [m or rad]
/// and its rate. The signal is copied; a table signal's points must
/// outlive `in`.
void sc_sim_inputs_set_shaker(scSimInputs *in, int drive,
                              const scSignal *position);

/// An external torque `torque` [N m] on the body of `link` about `axis`
/// (unit, in the link's frame: it turns with the link). Copied like the
/// shaker's signal.
void sc_sim_inputs_set_link_torque(scSimInputs *in, int link,
                                   const double axis[3],
                                   const scSignal *torque);

/// Sets every bound input to its value at time t [s] for the next step
/// (SID offsets, clutches, gear, brakes, crank torques, engine inputs,
/// drives, link torques, then the shaker and the external torque). Call
/// it once before sc_sim_settle (t = 0: the settle holds those inputs)
/// and before every sc_sim_step with t = sc_sim_time(s).
void sc_sim_inputs_apply(const scSimInputs *in, scSim *s, double t);

/// Starts each spin.<joint> input's joint at its value at t = 0 [rad/s]
/// (sc_sim_spin); call it after sc_sim_settle. False with sc_sim_spin's
/// message if one fails.
bool sc_sim_inputs_spin(const scSimInputs *in, scSim *s, scError *err);

#ifdef __cplusplus
}
#endif

#endif
