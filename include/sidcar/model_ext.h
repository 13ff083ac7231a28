/// @file model_ext.h
/// A `sidcar:` element kind of a program's own: its parser, registered
/// once (sc_model_register_ext), runs for each such element while a URDF
/// loads, with the loader's checks and file:line messages; what it parses
/// stays in the model (sc_model_ext_*) for the program's sim kind
/// (sidcar/sim_kind.h) to build from. The built-in elements are parsed by
/// src/model/ext_*.c the same way, into the model's typed arrays.
#ifndef SIDCAR_MODEL_EXT_API_H
#define SIDCAR_MODEL_EXT_API_H

#include <stdbool.h>

#include "sidcar/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/// One element being parsed (valid during the parse call only).
typedef struct scExtElement scExtElement;

/// Parses one element into *data (malloc'd; freed with the model by the
/// kind's free_data). False with a message (sc_ext_fail, or one of the
/// sc_ext_* checks below, which set it).
typedef bool (*scExtParseFn)(scExtElement *e, void **data);

/// Registers `element` ("sidcar:NAME") for every load from now on
/// (process-wide; call it before loading, from one thread). False if the
/// name is taken (a built-in or registered one), lacks the prefix, or the
/// table (32) is full.
bool sc_model_register_ext(const char *element, scExtParseFn parse,
                           void (*free_data)(void *data));

/// The element's source line and an attribute's text (NULL if absent).
int sc_ext_line(const scExtElement *e);
const char *sc_ext_attr(const scExtElement *e, const char *attr);
/// Every attribute of the element is in the NULL-terminated `allowed`,
/// and it has no child elements; else "FILE:LINE: <what>: unknown ...".
bool sc_ext_check_attrs(scExtElement *e, const char *const *allowed);
/// Attribute `attr` as one finite number (absent: *out unchanged, true
/// unless required).
bool sc_ext_number(scExtElement *e, const char *attr, bool required,
                   double *out);
/// Attribute `attr` names a joint of the model (its index in *out).
bool sc_ext_joint_attr(scExtElement *e, const char *attr, int *out);
/// Fails with "FILE:LINE: <element>: <message>".
bool sc_ext_fail(scExtElement *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/// A loaded model's elements of a registered kind: element, line, data.
typedef struct scModelExt {
  const char *element;  ///< the registered name (static)
  int line;
  void *data;
  void (*free_data)(void *data);
} scModelExt;

/// Number of `element` elements in m, and the i-th one's data (NULL if
/// out of range), in file order.
int sc_model_ext_count(const scModel *m, const char *element);
const void *sc_model_ext_data(const scModel *m, const char *element, int i);

#ifdef __cplusplus
}
#endif

#endif
