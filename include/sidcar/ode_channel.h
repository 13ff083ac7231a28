/// @file ode_channel.h
/// What a force element's channel did in the last step (scChannel) and its
/// unit kind: the record every ODE element exposes to recorders.
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations: docs/ode-elements.md. Included by sidcar/ode_sid.h.
#ifndef SIDCAR_ODE_CHANNEL_H
#define SIDCAR_ODE_CHANNEL_H

#ifdef __cplusplus
extern "C" {
#endif

/// What one channel did in the last step, for recording.
typedef struct scChannel {
  double x;       ///< deflection [m or rad]
  double v;       ///< deflection rate [m/s or rad/s]
  double spring;  ///< spl(x) [N or N m]
  double damping; ///< SID damping term [N or N m]
  double total;   ///< spring + damping: what the element applies [N or N m]
  double y;       ///< SID strain integral after the step [m s or rad s]:
                  ///< bounded only with omega_2 > 0 under a static preload
} scChannel;

/// Unit kinds of a recorded channel.
typedef enum scChannelKind {
  SC_CHANNEL_LINEAR = 0,  ///< m, m/s, N
  SC_CHANNEL_ANGULAR = 1, ///< rad, rad/s, N m
} scChannelKind;

#ifdef __cplusplus
}
#endif

#endif
