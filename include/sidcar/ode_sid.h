/// @file ode_sid.h
/// SID force elements on ODE: the "plugin" face. Usable from any ODE program
/// on its own dBodyID / dJointID, with no URDF and no sidcar model. Each
/// element reads ODE state, advances its SID states, and adds forces or
/// torques; call them before every dWorldStep (ODE clears its force
/// accumulators in each step), directly or through a scForceRegistry.
///
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations, conventions and what the elements do to vibration:
/// docs/ode-elements.md.
///
/// An umbrella: each concept has its own header, included here.
#ifndef SIDCAR_ODE_SID_H
#define SIDCAR_ODE_SID_H

#include "sidcar/axis_sid.h"       // SID on a hinge or slider axis
#include "sidcar/bushing.h"        // the 6-DOF SID bushing
#include "sidcar/force_registry.h" // per-step registry of force callbacks
#include "sidcar/ode_channel.h"    // scChannel: what a channel did
#include "sidcar/slider_frame.h"   // a slider's position and exact rate

#endif
