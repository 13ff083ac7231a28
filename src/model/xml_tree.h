// A plain C copy of an XML document: elements with their source line,
// attributes in order, element children in order and their text. The
// TinyXML adapter (urdf_loader.cpp) builds it; everything that interprets
// URDF works on it in C.
#ifndef SIDCAR_MODEL_XML_TREE_H
#define SIDCAR_MODEL_XML_TREE_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scXmlAttr {
  char *name;
  char *value;
} scXmlAttr;

typedef struct scXmlElem scXmlElem;
struct scXmlElem {
  char *name;               ///< tag as written, "link", "sidcar:sid"
  int line;                 ///< 1-based source line of the start tag
  int nattr, nchild;
  scXmlAttr *attr;          ///< nattr, in document order
  scXmlElem **child;        ///< nchild element children, in document order
  char *text;               ///< direct text content joined, NULL if none
  const scXmlElem *parent;  ///< NULL for the document node
};

/// Deepest element nesting the loader accepts (TinyXML parses recursively).
enum { SC_XML_MAX_DEPTH = 64 };

/// What the byte checks accept but the loader warns about.
typedef struct scXmlPrescan {
  /// Comments holding "--" or ending "--->" (invalid XML that TinyXML and
  /// urdfdom read), and the line of the first one's "--" (0: none).
  int dashdash_comments, dashdash_line;
} scXmlPrescan;

/// Checks the raw bytes before any XML parser sees them: no NUL or other
/// control bytes (tab, CR, LF are fine), valid UTF-8, elements nested no
/// deeper than SC_XML_MAX_DEPTH. "NAME:LINE: ..." in err on failure; what
/// passes but deserves a warning in *found (NULL: not wanted).
bool sc_xml_prescan(const char *text, size_t len, const char *name,
                    scXmlPrescan *found, scError *err);

/// A new element appended to parent's children (parent NULL: a document
/// node). NULL when out of memory.
scXmlElem *sc_xml_elem_new(scXmlElem *parent, const char *name, int line);
bool sc_xml_attr_add(scXmlElem *e, const char *name, const char *value);
bool sc_xml_text_append(scXmlElem *e, const char *text);
/// Frees an element and everything under it (NULL is fine).
void sc_xml_free(scXmlElem *e);

/// The attribute's value, NULL if absent.
const char *sc_xml_attr(const scXmlElem *e, const char *name);
/// The first child element with this tag, NULL if none.
const scXmlElem *sc_xml_child(const scXmlElem *e, const char *name);
/// The next sibling after `after` (a child of e) with this tag, or NULL.
const scXmlElem *sc_xml_next(const scXmlElem *e, const scXmlElem *after,
                             const char *name);
/// How many child elements have this tag.
int sc_xml_count(const scXmlElem *e, const char *name);

#ifdef __cplusplus
}
#endif

#endif
