// The URDF loader's working state and the helpers its stages share.
// Internal to the model layer. Stages, in order (model_load.c):
//   bytes (xml_tree.c) -> XML tree (urdf_loader.cpp, TinyXML) ->
//   standard URDF checks and the link tree (urdf_check.c, urdf_tree.c) ->
//   urdfdom's values (urdf_loader.cpp) -> geometry, meshes, colours
//   (geom.c) -> bodies (body.c) -> sidcar: elements (ext*.c).
#ifndef SIDCAR_MODEL_LOADER_H
#define SIDCAR_MODEL_LOADER_H

#include <stdbool.h>

#include "sidcar/model.h"
#include "xml_tree.h"

/// Names sorted for lookup: O(log n) per name.
typedef struct scNameIndex {
  const char **name; ///< sorted
  int *index;        ///< index[i]: the element of name[i]
  int n;
} scNameIndex;

/// Builds the index of names[0..n) (pointers are kept, not copied). If two
/// are equal, *dup_first / *dup_second receive the indices of the pair whose
/// second element comes first (else -1). False only when out of memory.
bool sc_names_build(scNameIndex *ix, const char *const *names, int n,
                    int *dup_first, int *dup_second);
int sc_names_find(const scNameIndex *ix, const char *name);
void sc_names_free(scNameIndex *ix);

/// A material defined in the file: at robot level, or inline in a visual
/// with a colour.
typedef struct scMaterialDef {
  const char *name;
  double rgba[4];
  bool has_color;
  int line;
} scMaterialDef;

/// Which number syntax applies: URDF's (what urdfdom accepts: leading
/// blanks only, vector components separated by spaces) or the sidcar:
/// elements' (any surrounding white space).
typedef enum scNumSyntax { SC_SYNTAX_URDF, SC_SYNTAX_SIDCAR } scNumSyntax;

typedef struct scLoader {
  const char *file;         ///< the file's name in messages
  const char *base_dir;     ///< relative mesh paths resolve here ("." )
  const char *package_path; ///< colon-separated, NULL: none
  scError *err;
  scModel *m;
  const scXmlElem *doc, *robot;
  scNumSyntax syntax;
  // standard URDF elements in model order (urdf_tree.c)
  const scXmlElem **link_xml;  ///< nlink
  const scXmlElem **joint_xml; ///< njoint
  scNameIndex link_ix, joint_ix;
  // materials by name (urdf_check.c)
  scMaterialDef *mat;
  int nmat;
  // the <visual>/<collision> elements urdfdom keeps, per link in model
  // order (urdf_check.c): kept[k][kept_first[k][i] ...]
  const scXmlElem **kept[2];
  int nkept[2];
  int *kept_first[2], *kept_count[2]; ///< nlink each
  scPose *pose0;            ///< link world poses at q = 0 (nlink)
  int *diag_line;           ///< source line of each diagnostic (sorting)
} scLoader;

enum { SC_VISUAL = 0, SC_COLLISION = 1 };

/// Sets "FILE:LINE: message" (LINE <= 0: "FILE: message"); returns false.
bool sc_ld_error(scLoader *ld, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/// Adds a diagnostic "FILE:LINE: message". False only when out of memory.
bool sc_ld_warn(scLoader *ld, int line, bool blocks_run, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/// An out-of-memory error; returns false.
bool sc_ld_oom(scLoader *ld);
/// A copy of s (malloc), or NULL with an out-of-memory error.
char *sc_ld_strdup(scLoader *ld, const char *s);
/// Grows *array (of *count elements of `size` bytes) by one zeroed element
/// and returns it; NULL with an out-of-memory error.
void *sc_ld_push(scLoader *ld, void *array_ptr, int *count, size_t size);

// --- attribute values (value.c) -----------------------------------------------

/// Parses one number in the given syntax. False if it is not a number or
/// not finite; *why says which ("is not a number", "is not finite").
bool sc_parse_number(const char *s, scNumSyntax syntax, double *out,
                     const char **why);
/// Attribute `attr` of e as a finite number. Absent: false with an error
/// if required, else true and *out left as it was. ctx names the element
/// in messages ("link 'base': <mass>").
bool sc_ld_number(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, bool required, double *out);
/// Attribute `attr` as exactly n finite numbers (same rules).
bool sc_ld_vector(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, int n, bool required, double *out);
/// A list of finite numbers (the text of e, or an attribute's value):
/// *out (malloc) and *count; at least one.
bool sc_ld_number_list(scLoader *ld, const scXmlElem *e, const char *ctx,
                       const char *what, const char *text, double **out,
                       int *count);
/// An <origin xyz rpy> element (NULL: identity) as a pose.
bool sc_ld_origin(scLoader *ld, const scXmlElem *origin, const char *ctx,
                  scPose *out);
/// A unit vector from attribute `attr` (3 numbers, not all 0): normalised.
bool sc_ld_axis(scLoader *ld, const scXmlElem *e, const char *ctx,
                const char *attr, bool required, double out[3]);
/// Attribute `attr` as one of choices (NULL-terminated); *out = its index.
/// Absent and not required: *out unchanged.
bool sc_ld_choice(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, const char *const *choices, bool required,
                  int *out);
/// Every attribute of e is in one of the NULL-terminated lists (a second
/// list may be NULL), else an error naming the unknown one.
bool sc_ld_known_attrs(scLoader *ld, const scXmlElem *e, const char *ctx,
                       const char *const *allowed, const char *const *more);
/// Every child element of e is in the NULL-terminated list; an entry
/// written "name?" may appear at most once.
bool sc_ld_known_children(scLoader *ld, const scXmlElem *e, const char *ctx,
                          const char *const *allowed);

// --- stages ---------------------------------------------------------------------

/// urdf_check.c: <robot>, unexpanded xacro, materials, every <link> and
/// <joint> on its own (values, geometry); fills ld->mat and ld->kept.
bool sc_urdf_check(scLoader *ld);
/// urdf_tree.c: names, references, one parent per link, no cycles, one
/// root; allocates m->link / m->joint in tree order (root first, each
/// link after its parent; joint i-1 holds link i) with names, lines and
/// parent/child indices.
bool sc_urdf_tree(scLoader *ld);
/// geom.c: after urdfdom filled the geometry: lines, colours, mesh paths
/// (diagnostics for missing files).
bool sc_geom_finish(scLoader *ld);
/// Resolves a mesh URI (package://, file://, relative, absolute) to an
/// existing file: a malloc'd path, or NULL with *why set.
char *sc_mesh_resolve(const scLoader *ld, const char *uri, const char **why);
/// body.c: joints finished (axes, limits), bodies merged through fixed
/// joints, diagnostics for what a run cannot simulate.
bool sc_body_build(scLoader *ld);
/// ext.c: every sidcar: element.
bool sc_ext_load(scLoader *ld);

/// Names of the joint types, index = scJointType.
extern const char *const sc_joint_type_names[];

#endif
