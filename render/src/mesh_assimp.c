// Mesh files for drawing, read through assimp's C API (docs/render.md):
// Collada, OBJ with its materials, STL, glTF and whatever else assimp
// reads. The file's node transforms and unit apply (assimp puts Collada's
// <unit meter=...> on the root node); its up axis does not: ROS meshes are
// drawn in the link's frame as their coordinates say, as rviz does (the
// Kobuki's board, declared Z_UP, lies flat on the body only so). Faces
// are triangulated, points and lines dropped, normals made where the file
// has none (smoothed across edges flatter than 40 degrees, as
// src/io/mesh_file.c does). Colours: a vertex's own colour, else its
// material's diffuse colour, times its diffuse texture sampled at the
// vertex (PNG or JPEG next to the file); a mesh with neither vertex
// colours nor a material of the file's own (STL, OBJ without .mtl) takes
// the URDF visual's colour.
#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <math.h>
#include <setjmp.h>
#include <stdio.h> // before jpeglib.h, which uses FILE

#include <jpeglib.h>
#include <png.h>

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "render_internal.h"

static const double kCreaseDeg = 40.0;
static const size_t kMaxTriangles = (size_t)20 * 1000 * 1000;
static const unsigned kMaxTexturePx = 8192; // a side

// --- textures ---------------------------------------------------------------

typedef struct Texture {
  unsigned char *rgba; // w * h * 4, top row first
  unsigned w, h;
} Texture;

static bool read_png(const char *path, Texture *t) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path))
    return false;
  if (img.width == 0 || img.height == 0 || img.width > kMaxTexturePx ||
      img.height > kMaxTexturePx) {
    png_image_free(&img);
    return false;
  }
  img.format = PNG_FORMAT_RGBA;
  t->w = img.width;
  t->h = img.height;
  t->rgba = malloc(PNG_IMAGE_SIZE(img));
  if (!t->rgba || !png_image_finish_read(&img, NULL, t->rgba, 0, NULL)) {
    png_image_free(&img);
    free(t->rgba);
    t->rgba = NULL;
    return false;
  }
  return true;
}

typedef struct JpegError {
  struct jpeg_error_mgr mgr;
  jmp_buf jump;
} JpegError;

static void jpeg_fail(j_common_ptr c) {
  longjmp(((JpegError *)c->err)->jump, 1);
}

static void jpeg_quiet(j_common_ptr c) { (void)c; }

static bool read_jpeg(const char *path, Texture *t) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return false;
  struct jpeg_decompress_struct d;
  JpegError e;
  unsigned char *volatile rgba = NULL;
  unsigned char *volatile row = NULL;
  d.err = jpeg_std_error(&e.mgr);
  e.mgr.error_exit = jpeg_fail;
  e.mgr.output_message = jpeg_quiet;
  if (setjmp(e.jump)) {
    jpeg_destroy_decompress(&d);
    fclose(fp);
    free(rgba);
    free(row);
    return false;
  }
  jpeg_create_decompress(&d);
  jpeg_stdio_src(&d, fp);
  jpeg_read_header(&d, TRUE);
  d.out_color_space = JCS_RGB;
  jpeg_start_decompress(&d);
  if (d.output_width == 0 || d.output_height == 0 ||
      d.output_width > kMaxTexturePx || d.output_height > kMaxTexturePx ||
      d.output_components != 3)
    longjmp(e.jump, 1);
  rgba = malloc((size_t)d.output_width * d.output_height * 4);
  row = malloc((size_t)d.output_width * 3);
  if (!rgba || !row)
    longjmp(e.jump, 1);
  while (d.output_scanline < d.output_height) {
    unsigned y = d.output_scanline;
    JSAMPROW rows[1] = {row};
    jpeg_read_scanlines(&d, rows, 1);
    for (unsigned x = 0; x < d.output_width; ++x) {
      unsigned char *p = rgba + ((size_t)y * d.output_width + x) * 4;
      memcpy(p, row + 3 * x, 3);
      p[3] = 255;
    }
  }
  jpeg_finish_decompress(&d);
  t->w = d.output_width;
  t->h = d.output_height;
  t->rgba = rgba;
  jpeg_destroy_decompress(&d);
  fclose(fp);
  free(row);
  return true;
}

// The texture file `name` as the material gives it, relative to the mesh
// file's folder. False (t->rgba NULL) when it cannot be read.
static bool read_texture(const char *mesh_path, const char *name, Texture *t) {
  memset(t, 0, sizeof *t);
  if (!*name || name[0] == '*') // embedded: not read
    return false;
  while (name[0] == '.' && name[1] == '/')
    name += 2;
  char path[4096];
  const char *slash = strrchr(mesh_path, '/');
  int dir = slash ? (int)(slash - mesh_path) + 1 : 0;
  if (name[0] == '/')
    dir = 0;
  if (snprintf(path, sizeof path, "%.*s%s", dir, mesh_path, name) >=
      (int)sizeof path)
    return false;
  const char *ext = strrchr(path, '.');
  if (!ext)
    return false;
  if (strcasecmp(ext, ".png") == 0)
    return read_png(path, t);
  if (strcasecmp(ext, ".jpg") == 0 || strcasecmp(ext, ".jpeg") == 0)
    return read_jpeg(path, t);
  return false;
}

// The texel at (u, v), repeating; v = 0 is the image's bottom row.
static void sample(const Texture *t, double u, double v, float out[4]) {
  u -= floor(u);
  v -= floor(v);
  unsigned x = (unsigned)(u * t->w), y = (unsigned)((1.0 - v) * t->h);
  if (x >= t->w)
    x = t->w - 1;
  if (y >= t->h)
    y = t->h - 1;
  const unsigned char *p = t->rgba + ((size_t)y * t->w + x) * 4;
  for (int i = 0; i < 4; ++i)
    out[i] = (float)(p[i] / 255.0);
}

// --- materials --------------------------------------------------------------

typedef struct Material {
  bool own;        // the file's own material (not assimp's default)
  float rgba[4];   // diffuse
  Texture texture; // diffuse texture, or rgba NULL
} Material;

static void read_materials(const struct aiScene *s, const char *path,
                           Material *mat, char *note, size_t cap) {
  for (unsigned i = 0; i < s->mNumMaterials; ++i) {
    const struct aiMaterial *m = s->mMaterials[i];
    Material *out = &mat[i];
    memset(out, 0, sizeof *out);
    struct aiString name;
    bool named = aiGetMaterialString(m, AI_MATKEY_NAME, &name) == AI_SUCCESS;
    out->own = !(named && strcmp(name.data, AI_DEFAULT_MATERIAL_NAME) == 0);
    struct aiColor4D c = {1, 1, 1, 1};
    if (aiGetMaterialColor(m, AI_MATKEY_COLOR_DIFFUSE, &c) != AI_SUCCESS)
      c.r = c.g = c.b = c.a = 1.0f;
    out->rgba[0] = c.r;
    out->rgba[1] = c.g;
    out->rgba[2] = c.b;
    out->rgba[3] = 1.0f; // opacity is the URDF's
    struct aiString tex;
    if (aiGetMaterialTexture(m, aiTextureType_DIFFUSE, 0, &tex, NULL, NULL,
                             NULL, NULL, NULL, NULL) == AI_SUCCESS &&
        !read_texture(path, tex.data, &out->texture) && note && !*note)
      snprintf(note, cap,
               "%s: texture '%s' not read (not found, or not a readable "
               "PNG or JPEG); drawn in its material colour",
               path, tex.data);
  }
}

// --- the scene's triangles --------------------------------------------------

typedef struct Build {
  const struct aiScene *s;
  const Material *mat;
  bool file_colours; // this pass: meshes coloured by the file (else the URDF's)
  float *vert;
  size_t n;
} Build;

// A mesh is coloured by the file when it has vertex colours or a material
// of the file's own.
static bool file_coloured(const Build *b, const struct aiMesh *m) {
  return m->mColors[0] ||
         (m->mMaterialIndex < b->s->mNumMaterials && b->mat[m->mMaterialIndex].own);
}

// A triangle whose corners are vertices of the mesh (assimp's validation
// step is not run: it refuses real files for harmless faults, such as two
// cameras of one name in the Kobuki's board).
static bool face_ok(const struct aiMesh *m, const struct aiFace *f) {
  return f->mNumIndices == 3 && f->mIndices[0] < m->mNumVertices &&
         f->mIndices[1] < m->mNumVertices && f->mIndices[2] < m->mNumVertices;
}

static void emit(Build *b, const struct aiMesh *m, const struct aiMatrix4x4 *t,
                 const struct aiMatrix3x3 *nt) {
  const Material *mat =
      m->mMaterialIndex < b->s->mNumMaterials ? &b->mat[m->mMaterialIndex] : NULL;
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    const struct aiFace *face = &m->mFaces[f];
    if (!face_ok(m, face))
      continue;
    for (int k = 0; k < 3; ++k) {
      unsigned i = face->mIndices[k];
      float *v = b->vert + b->n * SC_RENDER_MESH_STRIDE;
      struct aiVector3D p = m->mVertices[i];
      aiTransformVecByMatrix4(&p, t);
      struct aiVector3D nv = {0, 0, 1};
      if (m->mNormals) {
        nv = m->mNormals[i];
        aiTransformVecByMatrix3(&nv, nt);
      }
      double len = sqrt((double)nv.x * nv.x + (double)nv.y * nv.y +
                        (double)nv.z * nv.z);
      if (!(len > 0.0) || !isfinite(len)) {
        nv.x = nv.y = 0.0f;
        nv.z = len = 1.0;
      }
      v[0] = p.x;
      v[1] = p.y;
      v[2] = p.z;
      v[3] = (float)(nv.x / len);
      v[4] = (float)(nv.y / len);
      v[5] = (float)(nv.z / len);
      float c[4] = {1, 1, 1, 1};
      if (m->mColors[0]) {
        c[0] = m->mColors[0][i].r;
        c[1] = m->mColors[0][i].g;
        c[2] = m->mColors[0][i].b;
      } else if (mat) {
        memcpy(c, mat->rgba, sizeof c);
      }
      if (mat && mat->texture.rgba && m->mTextureCoords[0]) {
        float tx[4];
        sample(&mat->texture, m->mTextureCoords[0][i].x,
               m->mTextureCoords[0][i].y, tx);
        for (int j = 0; j < 3; ++j)
          c[j] *= tx[j];
      }
      for (int j = 0; j < 4; ++j)
        v[6 + j] = c[j] < 0.0f ? 0.0f : c[j] > 1.0f ? 1.0f : c[j];
      v[9] = 1.0f;
      b->n++;
    }
  }
}

// Walks the node tree in file order with the accumulated transform.
static void walk(Build *b, const struct aiNode *node,
                 const struct aiMatrix4x4 *parent, int depth, size_t *count) {
  if (depth > 256)
    return;
  struct aiMatrix4x4 t = *parent;
  aiMultiplyMatrix4(&t, &node->mTransformation);
  // Normals go by the inverse transpose of the linear part: its cofactor
  // matrix, up to the determinant's factor (normals are made unit later;
  // its sign is kept so that a mirroring node does not turn them inwards).
  struct aiMatrix3x3 a, nt;
  aiMatrix3FromMatrix4(&a, &t);
  nt.a1 = a.b2 * a.c3 - a.b3 * a.c2;
  nt.a2 = a.b3 * a.c1 - a.b1 * a.c3;
  nt.a3 = a.b1 * a.c2 - a.b2 * a.c1;
  nt.b1 = a.a3 * a.c2 - a.a2 * a.c3;
  nt.b2 = a.a1 * a.c3 - a.a3 * a.c1;
  nt.b3 = a.a2 * a.c1 - a.a1 * a.c2;
  nt.c1 = a.a2 * a.b3 - a.a3 * a.b2;
  nt.c2 = a.a3 * a.b1 - a.a1 * a.b3;
  nt.c3 = a.a1 * a.b2 - a.a2 * a.b1;
  double det = a.a1 * nt.a1 + a.a2 * nt.a2 + a.a3 * nt.a3;
  if (det < 0.0) {
    ai_real *e = &nt.a1;
    for (int i = 0; i < 9; ++i)
      e[i] = -e[i];
  }
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    if (node->mMeshes[i] >= b->s->mNumMeshes)
      continue;
    const struct aiMesh *m = b->s->mMeshes[node->mMeshes[i]];
    if (file_coloured(b, m) != b->file_colours)
      continue;
    if (count) {
      for (unsigned f = 0; f < m->mNumFaces; ++f)
        *count += face_ok(m, &m->mFaces[f]);
    } else {
      emit(b, m, &t, &nt);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    walk(b, node->mChildren[c], &t, depth + 1, count);
}

bool sc_render_mesh_read(const char *path, scRenderMesh *out, char *note,
                         size_t cap, scError *err) {
  memset(out, 0, sizeof *out);
  if (note && cap)
    *note = 0;
  struct aiPropertyStore *props = aiCreatePropertyStore();
  if (!props) {
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                             1);
  aiSetImportPropertyInteger(props, AI_CONFIG_PP_SBP_REMOVE,
                             aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  aiSetImportPropertyFloat(props, AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE,
                           (float)kCreaseDeg);
  const struct aiScene *s = aiImportFileExWithProperties(
      path,
      aiProcess_Triangulate | aiProcess_SortByPType |
          aiProcess_GenSmoothNormals,
      NULL, props);
  aiReleasePropertyStore(props);
  if (!s) {
    const char *why = aiGetErrorString();
    sc_error_set(err, "%s: not read: %s", path,
                 why && *why ? why : "assimp gives no reason");
    return false;
  }
  if (!s->mRootNode) {
    sc_error_set(err, "%s: not read: the file has no scene", path);
    aiReleaseImport(s);
    return false;
  }
  Material *mat = calloc(s->mNumMaterials ? s->mNumMaterials : 1, sizeof *mat);
  if (!mat) {
    sc_error_set(err, "%s: out of memory", path);
    aiReleaseImport(s);
    return false;
  }
  read_materials(s, path, mat, note, cap);
  Build b = {s, mat, true, NULL, 0};
  struct aiMatrix4x4 id;
  aiIdentityMatrix4(&id);
  size_t ntri[2] = {0, 0}; // coloured by the file, by the URDF
  for (int pass = 0; pass < 2; ++pass) {
    b.file_colours = pass == 0;
    walk(&b, s->mRootNode, &id, 0, &ntri[pass]);
  }
  size_t total = ntri[0] + ntri[1];
  bool ok = true;
  if (total == 0) {
    sc_error_set(err, "%s: no triangles (only points or lines, or nothing)",
                 path);
    ok = false;
  } else if (total > kMaxTriangles) {
    sc_error_set(err, "%s: %zu triangles, more than the %zu drawn", path, total,
                 kMaxTriangles);
    ok = false;
  } else {
    b.vert = malloc(total * 3 * SC_RENDER_MESH_STRIDE * sizeof *b.vert);
    if (!b.vert) {
      sc_error_set(err, "%s: out of memory for %zu triangles", path, total);
      ok = false;
    }
  }
  for (int pass = 0; ok && pass < 2; ++pass) {
    b.file_colours = pass == 0;
    walk(&b, s->mRootNode, &id, 0, NULL);
  }
  for (unsigned i = 0; i < s->mNumMaterials; ++i)
    free(mat[i].texture.rgba);
  free(mat);
  aiReleaseImport(s);
  if (!ok)
    return false;
  out->vert = b.vert;
  out->nvert = b.n;
  out->ncoloured = ntri[0] * 3;
  for (int i = 0; i < 3; ++i) {
    out->lo[i] = INFINITY;
    out->hi[i] = -INFINITY;
  }
  for (size_t v = 0; v < out->nvert; ++v)
    for (int i = 0; i < 3; ++i) {
      double x = out->vert[v * SC_RENDER_MESH_STRIDE + i];
      if (!isfinite(x)) {
        sc_error_set(err, "%s: a vertex is not finite", path);
        sc_render_mesh_free(out);
        return false;
      }
      out->lo[i] = fmin(out->lo[i], x);
      out->hi[i] = fmax(out->hi[i], x);
    }
  return true;
}

void sc_render_mesh_free(scRenderMesh *m) {
  if (!m)
    return;
  free(m->vert);
  memset(m, 0, sizeof *m);
}
