// The C face of the only C++ file (urdf_loader.cpp): TinyXML reads the
// text into a C element tree, and urdfdom's parse fills the standard URDF
// values of a model whose links and joints the C side has already named.
// No C++ type crosses this header; no exception leaves it.
#ifndef SIDCAR_MODEL_URDF_ADAPTER_H
#define SIDCAR_MODEL_URDF_ADAPTER_H

#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/model.h"
#include "xml_tree.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Parses xml[0, len) with TinyXML. Returns a document node ("#document",
/// line 0) whose children are the top-level elements; free it with
/// sc_xml_free. NULL with "NAME:LINE: malformed XML: ..." in err.
scXmlElem *sc_tinyxml_read(const char *xml, size_t len, const char *name,
                           scError *err);

/// Parses the same text with urdfdom (urdf::parseURDF, its messages kept
/// off stderr) and, for every m->link[i] and m->joint[j] (found by name),
/// fills what urdfdom read: inertial (mass, has_inertial, inertial pose,
/// inertia); visuals and collisions (appended to m->visual/m->collision
/// with type, size, mesh_uri, origin, link, and the link's first/count);
/// joint type, origin, axis as written, limits (has_limits: a <limit> was
/// given), effort, velocity, damping, friction. Lines, colours, mesh paths
/// and parent/child indices are the C side's. False with urdfdom's own
/// messages (no file or line) in err when urdfdom rejects the text.
bool sc_urdfdom_read(const char *xml, size_t len, scModel *m, scError *err);

#ifdef __cplusplus
}
#endif

#endif
