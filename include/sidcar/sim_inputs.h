/// @file sim_inputs.h
/// A run's prescribed inputs, bound to a sim's input vector (sidcar/sim.h)
/// and set at each step: a scenario's time tables (docs/scenarios.md) and
/// the command line's shaker and external torque signals. Names resolve
/// once, when bound; values are checked against each input's range then.
/// sc_run (sidcar/run.h) applies them; by hand:
///
///     scSim *s = sc_sim_create(model, &opt, &err);
///     scSimInputs *in = sc_sim_inputs_create(s, scenario, &err);
///     sc_sim_inputs_apply(in, s, 0.0); sc_sim_settle(s, &err);
///     sc_sim_inputs_spin(in, s, &err);
///     for each step: sc_sim_inputs_apply(in, s, sc_sim_time(s));
///                    sc_sim_step(s, &err);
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

/// Binds scenario `sc` (NULL: none) to the inputs of `s`: every input
/// name of sidcar/sim.h, and two that are not in the vector:
///   brake        every brake.<name> the scenario does not give itself
///   spin.<joint> [rad/s] the joint's start rate (sc_sim_inputs_spin)
/// NULL with "FILE:LINE: input 'NAME' ..." in err for a name that matches
/// nothing, or a value outside the input's range (or not whole for a whole
/// one). The scenario must outlive the result.
scSimInputs *sc_sim_inputs_create(scSim *s, const scScenario *sc,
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

/// Sets every bound input to its value at time t [s] for the next step.
/// Call it once before sc_sim_settle (t = 0: the settle holds those
/// inputs) and before every sc_sim_step with t = sc_sim_time(s).
void sc_sim_inputs_apply(const scSimInputs *in, scSim *s, double t);

/// Starts each spin.<joint> input's joint at its value at t = 0 [rad/s]
/// (sc_sim_spin); call it after sc_sim_settle. False with sc_sim_spin's
/// message if one fails.
bool sc_sim_inputs_spin(const scSimInputs *in, scSim *s, scError *err);

#ifdef __cplusplus
}
#endif

#endif
