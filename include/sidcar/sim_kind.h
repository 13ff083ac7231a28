/// @file sim_kind.h
/// How an element kind plugs into a run: one row of hooks (scSimKind) that
/// the simulation calls in table order, and the services a kind's build
/// uses (the ODE bodies and joints of the model, force callbacks, recorded
/// probes, named inputs). The built-in kinds (src/sim/kinds.c) use exactly
/// this; a program adds its own with sc_sim_register_kind before
/// sc_sim_create (tests/sim/toy_kind_test.c is a whole example).
///
/// The order of a step: every kind's `before` (drives are placed, contacts
/// found), then the force callbacks in the order they were added (a kind's
/// during its build, kinds in table order), dWorldStep, every kind's
/// `after` (constraint forces read). A kind's force callback, not its
/// `before`, is where it adds forces: the order of summation is then the
/// order of the table, whatever kinds a model has.
#ifndef SIDCAR_SIM_KIND_H
#define SIDCAR_SIM_KIND_H

#include <ode/ode.h>
#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/force_registry.h"
#include "sidcar/model.h"
#include "sidcar/sim.h"
#include "sidcar/sim_state.h"

#ifdef __cplusplus
extern "C" {
#endif

/// One element kind at run time. Every hook but build may be NULL; each
/// gets the pointer its build returned in *data.
typedef struct scSimKind {
  const char *name; ///< for messages ("clutch")
  /// Builds the kind's elements of the model (sc_sim_model): ODE joints,
  /// force callbacks, probes, inputs. *data (NULL before) is handed to the
  /// other hooks; it is given to `destroy` even when build fails. False
  /// with a message ("file:line: clutch 'c': ...", "out of memory").
  bool (*build)(scSim *s, void **data, scError *err);
  /// Before the force callbacks of each step (also while settling).
  void (*before)(scSim *s, void *data);
  /// After each dWorldStep (also while settling).
  void (*after)(scSim *s, void *data);
  /// Around the static-equilibrium relaxation: begin true before it,
  /// false after it (before `settled`).
  void (*settle)(scSim *s, void *data, bool begin);
  /// The model is at rest in its equilibrium (velocities zeroed): states
  /// settle at their deflections, what a step recorded is refreshed.
  void (*settled)(scSim *s, void *data);
  /// Velocities were set from outside (sc_sim_spin): forget the last step.
  void (*restart)(scSim *s, void *data);
  /// Frees what build made (in reverse table order, before the world).
  void (*destroy)(scSim *s, void *data);
  /// The kind's run state (what a step carries to the next and what a
  /// row records: SID states, relaxation states, last forces ...), written
  /// with sc_state_put (sidcar/sim_state.h) for --save-state. NULL: the
  /// kind has none.
  void (*save)(const scSim *s, void *data, scStateWriter *w);
  /// Reads back what `save` wrote, in its order, after the bodies were
  /// placed, and redoes what depends on them (a gear mesh's geometry).
  /// False, or reading past or short of the kind's bytes, refuses the
  /// state.
  bool (*load)(scSim *s, void *data, scStateReader *r);
  /// The kind's own coordinates for a linearisation (sidcar/sim_linear.h):
  /// states a step carries, that forces depend on and that no body's pose
  /// gives (a tire's contact-patch deflections, a shaft's twist), as they
  /// stand for the next step. Writes them into x (NULL: only counts) and
  /// returns how many. NULL: the kind has none.
  int (*coords)(const scSim *s, void *data, double *x);
  /// Sets them, before a step (the order and count of `coords`).
  void (*set_coords)(scSim *s, void *data, const double *x);
} scSimKind;

/// Appends a kind after the built-in ones, for every sc_sim_create from
/// now on (process-wide; call it before creating sims, from one thread).
/// False when the table is full (64 kinds) or the kind has no build.
bool sc_sim_register_kind(const scSimKind *kind);

/// What kind's build returned in *data for this run (NULL if none).
void *sc_sim_kind_data(const scSim *s, const scSimKind *kind);

// --- what a build uses ------------------------------------------------------

dWorldID sc_sim_world(const scSim *s);
/// The joint group ODE joints of the model live in (destroyed with it).
dJointGroupID sc_sim_joint_group(const scSim *s);
const scSimOptions *sc_sim_options(const scSim *s);
/// The ODE body of a link (0 for the world and links fixed to it, and for
/// link -1).
dBodyID sc_sim_link_body(const scSim *s, int link);
/// The ODE joint of model joint j (0 for fixed, floating or driven ones).
dJointID sc_sim_joint(const scSim *s, int joint);
/// A link's frame in its ODE body's frame (at the body's centre of mass).
scPose sc_sim_link_in_body(const scSim *s, int link);
/// A link's world pose at the model's zero configuration.
scPose sc_sim_link_zero(const scSim *s, int link);
/// True while sc_sim_settle relaxes the model.
bool sc_sim_settling(const scSim *s);

/// Adds a force callback (sidcar/force_registry.h) run every step; its
/// channels are recorded. False with "out of memory" in err.
bool sc_sim_add_force(scSim *s, const char *name, scForceFn fn, void *element,
                      const scChannel *channels, int nchannel,
                      const char *const *channel_names,
                      const scChannelKind *kinds, scError *err);

/// Adds a recorded column "name[unit]" read from *src after every step
/// (src must stay valid for the run). False with "out of memory" in err.
bool sc_sim_add_probe(scSim *s, const char *name, const double *src,
                      scError *err);
/// Probes "<element>.<what[k]>" reading src[k], k < n.
bool sc_sim_add_probes(scSim *s, const char *element,
                       const char *const what[], const double *const src[],
                       int n, scError *err);

/// Declares an input (sidcar/sim.h: the input vector). Returns its id,
/// -1 with a message in err (out of memory, a name taken).
int sc_sim_add_input(scSim *s, const scSimInputDef *def, scError *err);

#ifdef __cplusplus
}
#endif

#endif
