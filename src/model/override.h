// Attributes set over a URDF file's (`--set NAME=VALUE`, scOverride in
// sidcar/model.h): the file's text is edited in place of the attribute's
// value (or the attribute added to its start tag) and the loader then reads
// the edited text like any file, so a value set is checked exactly like a
// value written. The edit keeps every line where it was: messages about
// the rest of the file keep their file:line.
#ifndef SIDCAR_MODEL_OVERRIDE_H
#define SIDCAR_MODEL_OVERRIDE_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/model.h"

/// The text xml[0, len) of file `name` with the n overrides applied: a
/// malloc'd copy in *out (NUL-terminated, *out_len bytes) and the line of
/// each override's element in lines[i]. False with "option --set
/// NAME=VALUE: what is wrong" (no such element, child or attribute, a
/// control character in the value, an attribute set twice) or the file's
/// own "file:line: ..." (it is not XML) in err.
bool sc_override_text(const char *xml, size_t len, const char *name,
                      const scOverride *ov, int n, char **out,
                      size_t *out_len, int *lines, scError *err);

/// A load of the edited text failed with err: a message at the line of an
/// override's element is that override's ("option --set NAME=VALUE:
/// file:line: ..."); any other says which overrides were applied.
void sc_override_blame(const scOverride *ov, int n, const int *lines,
                       const char *name, scError *err);

#endif
