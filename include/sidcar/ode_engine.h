/// @file ode_engine.h
/// A reciprocating engine as a force element on plain ODE bodies, usable
/// from any ODE program: the crankshaft on a hinge in the block (or the
/// world), each piston on a slider in the block, the slider-crank closed
/// by the program's own joints (con-rods). Before every dWorldStep,
/// sc_ode_engine_apply reads the crank angle (continuous, relative to the
/// block) and rate, asks the engine layer (engine.h: pressures, starter,
/// friction, governor) for the forces of the step and applies them:
///   - on each piston the gas force (p - p_ambient) A along -axis of its
///     slider (the axis points from the crank to the cylinder head), and
///     on the block the opposite force through the piston's centre (one
///     line of action: the pair has no moment, so the gas torque reaches
///     the block only through the mechanism);
///   - starter + friction torque on the crank about the hinge axis, the
///     opposite torque on the block (the starter is bolted to it);
///   - the dyno torque on the crank only (its reaction goes to the ground).
/// With the block = the world (0) the reactions are not applied.
/// docs/ode-elements.md, docs/engine.md.
#ifndef SIDCAR_ODE_ENGINE_H
#define SIDCAR_ODE_ENGINE_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/engine.h"
#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What the engine did, up to the last apply.
typedef struct scOdeEngineInfo {
  double theta;            ///< crank angle, continuous [rad]
  double omega;            ///< crank speed relative to the block [rad/s]
  double first_firing_t;   ///< time of the first firing [s], -1 none yet
  long firings;            ///< cycles fired
  scEngineOutputs out;     ///< pressures, forces, torques of the last apply
  double dyno_torque;      ///< applied on the crank [N m] (signed)
  double starter_work;     ///< work done on the crank [J], since init
  double gas_work;         ///< by the gas on the pistons relative to the
                           ///< block [J]
  double friction_work;    ///< by friction (<= 0) [J]
  double dyno_work;        ///< by the dyno (<= 0) [J]
} scOdeEngineInfo;

typedef struct scOdeEngine {
  scEngine eng;            ///< the model (sc_engine_init; only read)
  scEngineState st;        ///< the engine layer's run state
  /// Commands, read at each apply, held until changed: starter, fuel,
  /// throttle 0..1, governor (1 at init: the idle governor sets the fuel
  /// fraction; 0: fuel_cmd does).
  scEngineInputs in;
  double dyno;             ///< dyno load [N m] (0 at init): a torque
                           ///< -dyno tanh(omega / 2 rad/s) on the crank
  dJointID crank;          ///< hinge: body 1 crankshaft, body 2 block
  dBodyID crank_body, block_body; ///< block_body 0: the world
  dJointID bore[SC_ENGINE_MAX_CYL]; ///< sliders: body 1 piston, body 2 block
  dBodyID piston[SC_ENGINE_MAX_CYL];
  bool holding;            ///< sc_ode_engine_hold is on
  bool have_last;          ///< *_applied valid (a step was applied)
  double raw_last;         ///< hinge angle at the last read [rad]
  double theta_applied;    ///< crank angle when the forces were set [rad]
  double slider_applied[SC_ENGINE_MAX_CYL]; ///< slider positions then [m]
  double crank_torque_applied[3]; ///< starter, friction, dyno then [N m]
  scOdeEngineInfo info;
} scOdeEngine;

/// Builds the engine model from `params` (copied) on the crank hinge
/// (body 1 the crankshaft, body 2 the block or 0 = the world) and one
/// slider a cylinder, bore[0 .. params->ncyl - 1], cylinder 1 first
/// (body 1 its piston, body 2 the crank hinge's body 2, the axis pointing
/// from the crank to the head). The crank angle starts at 0 here: build the
/// mechanism with cylinder 1 at its firing TDC (crank pins as
/// eng.pin_angle gives them). Inputs start off, the governor on. False with
/// a message starting "engine: " on bad parameters or joints.
bool sc_ode_engine_init(scOdeEngine *e, const scEngineParams *params,
                        dJointID crank, const dJointID bore[],
                        scError *err);

/// As sc_ode_engine_init without piston sliders: the pistons are no ODE
/// bodies (a reduced engine, sidcar/ode_engine_reduced.h) and the caller
/// applies the gas forces (info.out.force) and books their work; apply
/// adds only the crank's torques.
bool sc_ode_engine_init_crank(scOdeEngine *e, const scEngineParams *params,
                              dJointID crank, scError *err);

/// Reads the crank, books the work of the last step's forces, advances the
/// engine layer over dt [s] and adds this step's forces and torques. Call
/// before every dWorldStep; `time` [s] is the time at the step's start
/// (for info.first_firing_t). While held (sc_ode_engine_hold) it only
/// follows the crank angle and adds nothing.
void sc_ode_engine_apply(scOdeEngine *e, double dt, double time);

/// Holds the crank (true) or lets it go (false). Held, the crank hinge's
/// velocity motor keeps the crank still relative to the block (target 0,
/// up to 1e4 N m: the crank's static friction) and apply adds no forces:
/// for a static settle (e.g. with world damping) of a mechanism that
/// would otherwise leave its dead centre. Released, the motor is off
/// (dParamFMax 0). Held applies leave info alone and only take the hinge
/// angle as the reference of the next read, so theta goes on from where
/// it was, plus what the crank turns from the last held apply on; the
/// works are booked again from the second apply after the release.
void sc_ode_engine_hold(scOdeEngine *e, bool hold);

#ifdef __cplusplus
}
#endif

#endif
