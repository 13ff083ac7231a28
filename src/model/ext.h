// The sidcar: extension elements: one parser per element (ext_*.c), one
// row per element in the table of ext.c, and the helpers they share.
// Adding an element = one function + one table row (+ its page section in
// docs/urdf-extensions.md).
#ifndef SIDCAR_MODEL_EXT_H
#define SIDCAR_MODEL_EXT_H

#include "loader.h"

#include <stdio.h>

/// Parses one element; false with the message in ld->err.
typedef bool (*scExtParse)(scLoader *ld, const scXmlElem *e);
/// Writes the model's elements of one kind for `sidcar check` (NULL: none).
typedef void (*scExtDescribe)(const scModel *m, FILE *out);

bool sc_ext_sid(scLoader *ld, const scXmlElem *e);      // ext_sid.c
bool sc_ext_bushing(scLoader *ld, const scXmlElem *e);  // ext_bushing.c
bool sc_ext_loop(scLoader *ld, const scXmlElem *e);     // ext_joint.c
bool sc_ext_gear(scLoader *ld, const scXmlElem *e);     // ext_joint.c
bool sc_ext_drive(scLoader *ld, const scXmlElem *e);    // ext_joint.c
bool sc_ext_engine(scLoader *ld, const scXmlElem *e);   // ext_engine.c
bool sc_ext_crank_torque(scLoader *ld, const scXmlElem *e); // ext_crank_torque.c
bool sc_ext_tire(scLoader *ld, const scXmlElem *e);     // ext_tire.c
bool sc_ext_clutch(scLoader *ld, const scXmlElem *e);   // ext_clutch.c
bool sc_ext_damper(scLoader *ld, const scXmlElem *e);   // ext_damper.c
bool sc_ext_shaft(scLoader *ld, const scXmlElem *e);    // ext_shaft.c
bool sc_ext_brake(scLoader *ld, const scXmlElem *e);    // ext_brake.c
bool sc_ext_rotors(scLoader *ld, const scXmlElem *e);   // ext_rotors.c
void sc_ext_sid_describe(const scModel *m, FILE *out);
void sc_ext_bushing_describe(const scModel *m, FILE *out);
void sc_ext_loop_describe(const scModel *m, FILE *out);
void sc_ext_gear_describe(const scModel *m, FILE *out);
void sc_ext_drive_describe(const scModel *m, FILE *out);
void sc_ext_engine_describe(const scModel *m, FILE *out);
void sc_ext_crank_torque_describe(const scModel *m, FILE *out);
void sc_ext_tire_describe(const scModel *m, FILE *out);
void sc_ext_clutch_describe(const scModel *m, FILE *out);
void sc_ext_damper_describe(const scModel *m, FILE *out);
void sc_ext_shaft_describe(const scModel *m, FILE *out);
void sc_ext_brake_describe(const scModel *m, FILE *out);
void sc_ext_rotors_describe(const scModel *m, FILE *out);
/// One SID parameter block on the rest of a line (sid, bushing channels).
void sc_ext_sid_describe_params(FILE *out, const scSidParams *p,
                                bool rotational);

/// True for a built-in element name ("sidcar:sid", ...).
bool sc_ext_builtin(const char *element);
// Registered kinds (ext_registered.c, sidcar/model_ext.h).
bool sc_ext_registered_known(const char *element);
bool sc_ext_registered_parse(scLoader *ld, const scXmlElem *e);
/// Appends ", sidcar:x" for each registered kind to out.
void sc_ext_registered_names(char *out, size_t cap);
/// A count line for each registered kind m has (sidcar check).
void sc_ext_registered_describe(const scModel *m, FILE *out);
/// Frees the registered kinds' elements of m (sc_model_free).
void sc_model_ext_free_all(scModel *m);

/// The attributes of a SID parameter block (k, loss, omega1, ...).
extern const char *const sc_ext_sid_attrs[];

/// A SID parameter block: the attributes of e and its <stop>/<table>
/// children. p owns a table curve on success (and on failure: release it).
bool sc_ext_sid_block(scLoader *ld, const scXmlElem *e, const char *ctx,
                      scSidParams *p);
/// A deep copy of a parameter block (its table copied): false when out
/// of memory.
bool sc_ext_sid_copy(scLoader *ld, const scSidParams *from, scSidParams *to);

/// Attribute `attr` names a link; "world" means the ground (-1) where
/// world_ok, unless the root link is itself named "world".
bool sc_ext_link(scLoader *ld, const scXmlElem *e, const char *ctx,
                 const char *attr, bool world_ok, int *out);
/// Attribute `attr` names a joint whose type is in `types` (a bit per
/// scJointType); `what` words the allowed types for the message.
bool sc_ext_joint(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, unsigned types, const char *what,
                  int *out);
/// The element's name: attribute `attr`, or def when absent (def NULL:
/// required). A malloc'd copy in *out.
bool sc_ext_name(scLoader *ld, const scXmlElem *e, const char *ctx,
                 const char *def, char **out);
/// The world pose of frame `f` given in link `link`'s frame (-1: world).
scPose sc_ext_world(const scLoader *ld, int link, const scPose *f);
/// Frame `world` expressed in link `link`'s frame at the zero configuration.
scPose sc_ext_in_link(const scLoader *ld, int link, const scPose *world);
/// "world" or the link's name, for messages.
const char *sc_ext_link_name(const scLoader *ld, int link);
/// The body a link belongs to; -1 (the world) for -1 and for links of the
/// world body.
int sc_ext_body(const scLoader *ld, int link);

#define SC_TYPE_BIT(t) (1u << (unsigned)(t))

#endif
