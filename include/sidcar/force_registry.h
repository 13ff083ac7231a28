/// @file force_registry.h
/// The per-step registry of force callbacks: runs every element before
/// dWorldStep and names their channels for recorders.
/// Units: SI. Translational channels m, m/s, N; rotational rad, rad/s, N m.
/// Frames: a body's frame is ODE's body frame (at its centre of mass).
/// Derivations: docs/ode-elements.md. Included by sidcar/ode_sid.h.
#ifndef SIDCAR_FORCE_REGISTRY_H
#define SIDCAR_FORCE_REGISTRY_H

#include "sidcar/axis_sid.h"
#include "sidcar/bushing.h"
#include "sidcar/ode_channel.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A force callback: read state, advance internal states, add forces.
typedef void (*scForceFn)(void *element, double dt);

typedef struct scForceRegistry scForceRegistry;

/// An empty registry; NULL when out of memory.
scForceRegistry *sc_force_registry_create(void);
/// Frees the registry and its copies of names (not the elements); NULL ok.
void sc_force_registry_destroy(scForceRegistry *r);

/// Registers a callback; `name` (copied) names it in recordings. The
/// element exposes `nchannel` channels (may be 0) with these names (e.g.
/// "z", "rx"; copied) and kinds (NULL: all linear); `channels` points into
/// the element (read at each query, not copied). Returns the entry index,
/// -1 on failure (NULL r, fn or name, nchannel < 0, NULL channels or names
/// for nchannel > 0, out of memory).
int sc_force_registry_add(scForceRegistry *r, const char *name, scForceFn fn,
                          void *element, const scChannel *channels,
                          int nchannel, const char *const *channel_names,
                          const scChannelKind *kinds);

/// Shorthands for the built-in elements: an axis SID has one channel "x"
/// (linear for a slider, angular for a hinge); a bushing has six, "x", "y",
/// "z" (linear) and "rx", "ry", "rz" (angular).
int sc_force_registry_add_axis_sid(scForceRegistry *r, const char *name,
                                   scOdeAxisSid *e);
int sc_force_registry_add_bushing(scForceRegistry *r, const char *name,
                                  scOdeBushing *b);

/// Runs every callback in registration order (call before dWorldStep).
void sc_force_registry_apply(scForceRegistry *r, double dt);

/// Introspection for recorders. Out-of-range indices give 0, NULL or
/// SC_CHANNEL_LINEAR.
int sc_force_registry_count(const scForceRegistry *r);
const char *sc_force_registry_name(const scForceRegistry *r, int i);
int sc_force_registry_channel_count(const scForceRegistry *r, int i);
const char *sc_force_registry_channel_name(const scForceRegistry *r, int i,
                                           int c);
scChannelKind sc_force_registry_channel_kind(const scForceRegistry *r, int i,
                                             int c);
const scChannel *sc_force_registry_channel(const scForceRegistry *r, int i,
                                           int c);

#ifdef __cplusplus
}
#endif

#endif
