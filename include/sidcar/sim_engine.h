/// @file sim_engine.h
/// The sidcar:engine elements of a run (src/sim/engine_element.c): their
/// inputs (starter, fuel, throttle, governor, fuel fraction, dyno load) and
/// what they did. docs/engine.md.
#ifndef SIDCAR_SIM_ENGINE_H
#define SIDCAR_SIM_ENGINE_H

#include <stdbool.h>

#include "sidcar/engine.h"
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

/// What an engine did, up to the last step.
typedef struct scSimEngineInfo {
  double theta;            ///< crank angle, continuous [rad]
  double omega;            ///< crank speed relative to the block [rad/s]
  double first_firing_t;   ///< time of the first firing [s], -1 none yet
  long firings;            ///< cycles fired
  scEngineOutputs out;     ///< pressures, forces, torques of the last step
  double dyno_torque;      ///< applied on the crank [N m] (signed)
  double starter_work;     ///< work done on the crank [J], since t = 0
  double gas_work;         ///< by the gas on the pistons relative to the
                           ///< block [J]
  double friction_work;    ///< by friction (<= 0) [J]
  double dyno_work;        ///< by the dyno (<= 0) [J]
} scSimEngineInfo;

const scSimEngineInfo *sc_sim_engine_info(const scSim *s, int engine);
/// The engine model (parameters and derived values).
const scEngine *sc_sim_engine_model(const scSim *s, int engine);

#ifdef __cplusplus
}
#endif

#endif
