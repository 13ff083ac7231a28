/// @file yaml_doc.h
/// The hardened YAML reader of the scenarios (sidcar/scenario.h) and the
/// sweep specs (docs/sweep.md): a document as a compact tree built from
/// libyaml's events (its own document loader takes about 25 times the
/// file in memory; this about 2): nodes in one array, a collection's
/// children contiguous in `kid` (a mapping's as key, value, key, value),
/// scalars' text in one arena. Limits: one document, no aliases, 16
/// levels, 256 MiB, no byte-order mark or NUL byte, no key given twice in
/// a mapping; every error "file:line: ...".
#ifndef SIDCAR_YAML_DOC_H
#define SIDCAR_YAML_DOC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum scYamlType {
  SC_YAML_SCALAR,
  SC_YAML_SEQUENCE,
  SC_YAML_MAPPING
} scYamlType;

typedef struct scYamlNode { // 12 bytes: a large table is millions of them
  unsigned type : 2;  ///< scYamlType
  unsigned plain : 1; ///< a scalar written plain (not quoted)
  unsigned line : 29; ///< where it starts, 1-based (a file's lines are
                      ///< fewer: 256 MiB at most)
  uint32_t a, b;      ///< scalar: text offset; collection: first kid, count
                      ///< (a mapping's: its pairs)
} scYamlNode;

typedef struct scYamlDoc {
  scYamlNode *node;
  size_t nnode, cap_node;
  uint32_t *kid;
  size_t nkid, cap_kid;
  char *text;
  size_t ntext, cap_text;
  uint32_t root; ///< UINT32_MAX: no node
  int lines;     ///< the file's (an empty node at its end is on the last)
} scYamlDoc;

/// Reads size bytes of YAML named `path` in messages into d (free it with
/// sc_yaml_doc_free, also after a failure). `what` words the kind of
/// file in messages ("a scenario": "a second YAML document: a scenario
/// is one document").
bool sc_yaml_doc_read(const char *text, size_t size, const char *path,
                      const char *what, scYamlDoc *d, scError *err);
/// The same from a file (at most 256 MiB).
bool sc_yaml_doc_load(const char *path, const char *what, scYamlDoc *d,
                      scError *err);
void sc_yaml_doc_free(scYamlDoc *d);

/// The root node, NULL for an empty document.
static inline const scYamlNode *sc_yaml_root(const scYamlDoc *d) {
  return d->root == UINT32_MAX ? NULL : &d->node[d->root];
}
/// Child i of a collection (a mapping's key k is 2k, its value 2k + 1).
static inline const scYamlNode *sc_yaml_kid(const scYamlDoc *d,
                                            const scYamlNode *n, size_t i) {
  return &d->node[d->kid[n->a + i]];
}
/// A scalar's text (NUL-terminated).
static inline const char *sc_yaml_text(const scYamlDoc *d,
                                       const scYamlNode *n) {
  return d->text + n->a;
}

/// A decimal number as written by people: [+-]digits[.digits][e[+-]digits]
/// (either side of the point may be empty, not both). Not YAML 1.1's
/// 0x1f, 0o17, 1_000 or strtod's hex floats, nan and inf.
bool sc_yaml_decimal(const char *s);
/// YAML's and C's spellings of NaN and infinity: .nan, .inf, -.Inf, nan,
/// inf, infinity.
bool sc_yaml_non_finite_word(const char *s);

/// A text of the file fit for a one-line message: at most 40 bytes, a
/// control character (a quoted "\n") shown as '?', '~' where it is cut.
typedef struct scYamlShown { char s[48]; } scYamlShown;
scYamlShown sc_yaml_shown(const char *text);

#ifdef __cplusplus
}
#endif

#endif
