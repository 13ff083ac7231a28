/// @file sim_engine.h
/// The sidcar:engine elements of a run (src/sim/engine_element.c, built on
/// the ODE element sidcar/ode_engine.h): their
/// inputs (starter, fuel, throttle, governor, fuel fraction, dyno load) and
/// what they did. docs/engine.md.
#ifndef SIDCAR_SIM_ENGINE_H
#define SIDCAR_SIM_ENGINE_H

#include <stdbool.h>

#include "sidcar/engine.h"
#include "sidcar/ode_engine.h"
#include "sidcar/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Number of engines; index of the one named `name` (-1 if none).
int sc_sim_engine_count(const scSim *s);
int sc_sim_engine_index(const scSim *s, const char *name);

/// The input id (sidcar/sim.h, sc_sim_set_input) of engine i's input
/// `input`, -1 if none. Its inputs, held until changed, are named
/// "<engine>.<input>" (the first engine's also "<input>"):
///   starter   1 engaged / 0 off                    [-]
///   fuel      1 ignition and injection on / 0 cut  [-]
///   throttle  0..1                                 [-]
///   governor  1 idle governor on (the start) / 0 off [-]
///   fuel_cmd  fuel fraction 0..1 with the governor off [-]
///   dyno      load torque >= 0 on the crank against its rotation [N m],
///             with its reaction on the ground (a dynamometer)
int sc_sim_engine_input(const scSim *s, int i, const char *input);

/// What an engine did, up to the last step: the ODE element's info
/// (sidcar/ode_engine.h: crank angle and speed, first firing time,
/// firings, outputs of the last step, dyno torque, works since t = 0).
typedef scOdeEngineInfo scSimEngineInfo;

const scSimEngineInfo *sc_sim_engine_info(const scSim *s, int engine);
/// The engine model (parameters and derived values).
const scEngine *sc_sim_engine_model(const scSim *s, int engine);

#ifdef __cplusplus
}
#endif

#endif
