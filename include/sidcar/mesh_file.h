/// @file mesh_file.h
/// Triangle meshes from STL (binary or ASCII) and OBJ files, for collision
/// (src/sim/contact.c); the renderer reads mesh files through assimp
/// (render/src/mesh_assimp.c, docs/render.md).
#ifndef SIDCAR_MESH_FILE_H
#define SIDCAR_MESH_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A triangle soup: 3 vertices per triangle, each position then normal
/// (6 floats), in the mesh's own frame.
typedef struct scTriMesh {
  float *vn;           ///< 6 * 3 * ntri floats: x y z nx ny nz per vertex
  size_t ntri;         ///< triangles
  double lo[3], hi[3]; ///< bounding box of the positions
} scTriMesh;

/// Loads an STL (binary or ASCII) or OBJ file, chosen by content and
/// extension. False with "path: what is wrong" (or "path:line: ...").
bool sc_mesh_load(const char *path, scTriMesh *out, scError *err);

/// The same from memory; `name` stands for the file in messages and its
/// extension picks the format.
bool sc_mesh_load_memory(const char *name, const unsigned char *data,
                         size_t len, scTriMesh *out, scError *err);

/// Computes lo/hi from the vertices.
void sc_mesh_bounds(scTriMesh *m);

/// Frees the vertices (the struct itself is the caller's).
void sc_mesh_free(scTriMesh *m);

#ifdef __cplusplus
}
#endif

#endif
