// Internal parts of the renderer, shared between its files (not installed).
#ifndef SIDCAR_RENDER_INTERNAL_H
#define SIDCAR_RENDER_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/model.h"
#include "sidcar/mesh_file.h"
#include "sidcar/render.h"

// --- triangle meshes (mesh_file.c, shapes.c) --------------------------------

// Meshes: include/sidcar/mesh_file.h (scTriMesh, sc_mesh_load, ...).

// Unit primitives: a box with edges 1 centred at the origin; a cylinder of
// radius 1 and length 1 along z centred at the origin; a sphere of radius
// 1; a cone of radius 1 from z = 0 to its apex at z = 1.
bool sc_render_shape_box(scTriMesh *out);
bool sc_render_shape_cylinder(scTriMesh *out, int segments);
bool sc_render_shape_sphere(scTriMesh *out, int segments, int rings);
bool sc_render_shape_cone(scTriMesh *out, int segments);


// A mesh file read for drawing through assimp (mesh_assimp.c): triangles
// in the file's frame (its node transforms and unit applied), each vertex
// SC_RENDER_MESH_STRIDE floats: x y z, nx ny nz (unit), r g b a.
enum { SC_RENDER_MESH_STRIDE = 10 };
typedef struct scRenderMesh {
  float *vert;
  size_t nvert;        // 3 a triangle
  size_t ncoloured;    // the first ncoloured vertices have the file's colours;
                       // the others take the URDF visual's colour
  double lo[3], hi[3]; // bounding box of the positions
} scRenderMesh;

// Reads any format assimp reads (Collada, OBJ and its .mtl, STL, glTF,
// ...). False with "path: not read: why". `note` (cap bytes, may be NULL)
// receives a warning that does not stop the drawing (a texture not read),
// or "".
bool sc_render_mesh_read(const char *path, scRenderMesh *out, char *note,
                         size_t cap, scError *err);
void sc_render_mesh_free(scRenderMesh *m);

// --- poses and camera (camera.c) ---------------------------------------------

// Column-major 4x4 (OpenGL's layout) of a pose.
void sc_render_pose_matrix(const scPose *p, double m[16]);
// a * b (both poses): the pose of b's frame in a's parent.
scPose sc_render_pose_mul(const scPose *a, const scPose *b);
// R(q) v + p.
void sc_render_pose_apply(const scPose *p, const double v[3], double out[3]);

// The camera's part of a scene's checks: field of view, mode, eye and
// target, angles and distance, the link followed or orbited. False with a
// message "render: camera ..." in err.
bool sc_render_camera_check(const scRenderScene *s, scError *err);

// The view of a scene whose visuals span lo..hi (lo > hi: none) in an
// image of width x height: the camera's eye and target from its mode
// (fixed; framing the bounding box; following or orbiting a link), the
// distance that fits the box when none is given, and the clipping planes.
void sc_render_resolve_view(const scRenderScene *s, const double lo[3],
                            const double hi[3], int width, int height,
                            scRenderView *v);

// The ground grid's spacing [m]: the scene's, else a power of ten that
// suits a model spanning lo..hi.
double sc_render_grid_spacing(const scRenderGround *g, const double lo[3],
                              const double hi[3]);

// View and projection matrices (column-major) of a resolved view.
void sc_render_view_matrices(const scRenderView *v, double view[16],
                             double proj[16]);

// --- PNG (png_write.c) -------------------------------------------------------

// What libdeflate and ISA-L encoding keep between images of one thread:
// the filtered rows, the PNG, the compressor or its level buffer (malloc'd
// anew for every frame, the buffers cost page faults worth a third of the
// encoding).
typedef struct scPngScratch {
  unsigned char *raw, *png;
  size_t raw_cap, png_cap;
  struct libdeflate_compressor *compressor;
  int level; // the compressor's
  unsigned char *isal_level_buf;
  size_t isal_level_cap;
} scPngScratch;

// Whether the settings can be used; if not, why (a phrase) in why.
bool sc_png_check_settings(const scPngSettings *st, char *why, size_t cap);

// sc_png_write with the scratch (zeroed the first time) kept by the caller.
// png_rows: rgb's rows are the PNG's own (stride width * 3 + 1, a 0 byte,
// "no filter", before each, rgb[-1] the first): with no row filter and a
// whole-buffer deflater they are compressed where they lie, no copy.
bool sc_png_write_with(const char *path, const unsigned char *rgb, int width,
                       int height, size_t stride, bool png_rows,
                       const scPngSettings *settings, scPngScratch *scratch,
                       scError *err);
void sc_png_scratch_free(scPngScratch *s);

// --- instruction sets (isa.c) ------------------------------------------------

// Kernels built for several (the same bytes from each): the best this CPU
// has, or one of them.
enum { SC_ISA_BEST = -1, SC_ISA_SSE2, SC_ISA_AVX2, SC_ISA_AVX512 };
// Whether this CPU (and build) has it.
bool sc_render_isa_has(int isa);
int sc_render_isa_best(void);

// --- the ground on the CPU (ground.c) ----------------------------------------

// The ground's look: what the ground's fragment shader takes as uniforms.
typedef struct scGroundLook {
  float light_cell[3], dark_cell[3], line_colour[3], fog_colour[3]; // 0..1
  float line_half;        // half a grid line's width [cells]
  double grid_m;          // grid spacing [m]
  double fog_start_m, fog_end_m; // linear fog over these depths [m]
} scGroundLook;

// Composites the ground under a drawing of rw x rh pixels (RGBA with
// premultiplied colours, bottom row first, through view v): each pixel
// becomes its colour plus (1 - alpha) times the ground's colour where its
// ray meets the ground (the fog colour where it does not), alpha 1 (or
// into rgb, below). For an
// eye above the ground; false (nothing done) on a target too far out for
// the grid's cells or out of memory.
// isa: SC_ISA_BEST, or the kernel to use (false when the CPU lacks it).
// rgb: NULL, or an RGB image (rw x rh, top row first, its rows rgb_stride
// bytes apart) that receives the
// result instead of the drawing, and luma and layer (both NULL, or both
// rw x rh; false if one only) its luma as sc_render_fxaa computes it and
// the drawing's key for fxaa: (alpha + the luma of its premultiplied
// colour + 1) / 2, 0 where nothing was drawn.
// drawn: NULL (all of it), or the part of the image that holds a drawing,
// {x0, y0, x1, y1} (x0 <= x < x1, y0 <= row < y1, the bottom row 0):
// nothing is drawn outside it (the renderer's framebuffer covers only that
// part, renderer.c). rgba: that part's first pixel (x0, y0), its rows
// `stride` pixels apart. Into the drawing (rgb NULL), the part must be all
// of it.
bool sc_render_ground_under(unsigned char *rgba, int stride,
                            const int drawn[4], unsigned char *rgb,
                            size_t rgb_stride, unsigned char *luma,
                            unsigned char *layer, int rw, int rh,
                            const scRenderGround *g, const scRenderView *v,
                            const scGroundLook *look, int isa);

// What every pixel of a frame needs. Positions are relative to (target x,
// target y, 0), so that floats keep their precision however far the model
// has gone; a ray is taken with an eye-space depth of 1, so that its
// parameter at the ground is the depth there.
typedef struct scGroundConsts {
  float ex, ey;         // the eye, x and y [m]
  float dxx, dxy;       // the ray's change per pixel along a row, x and y
  float dyx, dyy;       // ... per row
  float ndx;            // n . the ray's change per pixel (n: the plane's normal)
  float k;              // d0 - n.eye [m]: negative, the eye above the plane
  float cx1, cy1;       // ndx / k, ndy / k [1/m]
  float icg, ig;        // cells per metre, along x (on the slope) and y
  float offx, offy;     // the target's fractional cell
  int parity;           // its whole cells, x + y, mod 2
  float half;           // half a line [cells]
  float near_m, extent_m, fog_end_m, inv_fog_m;
  float L[3], K[3], N[3], F[3], mean[3]; // light, dark, line, fog, far mean
} scGroundConsts;

// The cells' rates per pixel along the ground's two axes where the ray
// meets it at depth t, lx, ly from the eye (the shader's fwidth: the
// change over a row plus over a column): with t = k / nd, d(hit) =
// t (dD - (n.dD / k) (hit - eye)). For the kernel and ground.c's row test.
static inline void sc_ground_rates(const scGroundConsts *c, float t, float lx,
                                   float ly, float *wcx, float *wcy) {
  *wcx = t *
         (__builtin_fabsf(c->dxx - c->cx1 * lx) +
          __builtin_fabsf(c->dyx - c->cy1 * lx)) *
         c->icg;
  *wcy = t *
         (__builtin_fabsf(c->dxy - c->cx1 * ly) +
          __builtin_fabsf(c->dyy - c->cy1 * ly)) *
         c->ig;
}

// What a row's pixels see (ground.c decides, the kernel follows):
enum {
  SC_GROUND_ANY,  // anything: each pixel is tested
  SC_GROUND_SKY,  // none meets the ground: the fog's colour
  SC_GROUND_NEAR, // all meet it nearer than the fog and the lines' fade,
                  // with the same n . ray (c->ndx is 0)
};
// The kernel (ground_row.h): n pixels of a row from x0 on, the ray
// D0 + x DX (what they see: kind, above), the ground's colour
// composited under rgba (the drawing's pixels, premultiplied; NULL:
// nothing drawn there) into out: RGBA with alpha 1 (out_step 4: may be
// the drawing itself), or RGB (3) with, where luma and layer are given,
// fxaa's luma and the drawing's key. The colours in c are scaled to
// 0..255 with 0.5 added (ground.c).
#define SC_GROUND_ROW_ARGS                                                     \
  const scGroundConsts *c, float d0x, float d0y, float nd0, int x0, int n,     \
      int kind, const unsigned char *rgba, unsigned char *out, int out_step,   \
      unsigned char *restrict luma, unsigned char *restrict layer
void sc_render_ground_row_sse2(SC_GROUND_ROW_ARGS);
void sc_render_ground_row_avx2(SC_GROUND_ROW_ARGS);
void sc_render_ground_row_avx512(SC_GROUND_ROW_ARGS);



// --- a frame between OpenGL and the image (drawing.c) ---------------------

// What OpenGL drew and what finishing it needs: filled by the renderer
// (renderer.c), read by drawing.c.
typedef struct scRenderDrawing {
  int width, height, supersample; // the image [px]; the drawing's scale
  bool fxaa;
  bool cpu_ground; // the ground is the CPU's, composited under the drawing
  // The drawing: RGBA, premultiplied, rows bottom first, of width x height
  // times supersample; OpenGL drew the part {x0, y0, x1, y1} of it only
  // (all of it unless the ground is the CPU's at the image's size), whose
  // first pixel is at rgba, its rows stride pixels apart.
  unsigned char *rgba; // (the renderer's buffer)
  int stride, part[4];
  unsigned char *luma, *layer; // fxaa's scratch, width * height each
  scRenderGround ground;
  scRenderView view;
  scGroundLook look;
  int fxaa_rect[4]; // image pixels, x0, y0, x1, y1 (top row first)
  char lines[SC_RENDER_MAX_LINES][SC_RENDER_LINE]; // the overlay's text
  int nline;
} scRenderDrawing;

// The image from d (width x height, RGB, top row first, its rows stride
// bytes apart).
bool sc_render_drawing_finish(const scRenderDrawing *d, unsigned char *rgb,
                              size_t stride, scError *err);

// --- edge anti-aliasing (fxaa.c) --------------------------------------------

// Reads the RGB image `in`, writes it to `out` (the same buffer: in place)
// with the pixels of the rectangle x0 <= x < x1, y0 <= y < y1 smoothed;
// luma is scratch of w * h bytes, or `in`'s luma already (luma_ready: made
// by sc_render_ground_under). layer: NULL, or w * h keys (top row first)
// of OpenGL's drawing over the CPU's ground (sc_render_ground_under): only
// a pixel whose cross (itself and its four neighbours) spans an edge of
// the drawing, kLayerEdge of the key or more, is smoothed (the ground is
// anti-aliased already: its lines, also seen through a translucent
// visual, are no staircase).
void sc_render_fxaa(const unsigned char *in, unsigned char *out,
                    unsigned char *luma, bool luma_ready,
                    const unsigned char *layer, int w, int h, size_t stride,
                    int x0, int y0, int x1, int y1);
// ... with a given kernel (fxaa.c built for each; false when the CPU
// lacks it).
bool sc_render_fxaa_isa(const unsigned char *in, unsigned char *out,
                        unsigned char *luma, bool luma_ready,
                        const unsigned char *layer, int w, int h,
                        size_t stride, int x0, int y0, int x1, int y1,
                        int isa);
#define SC_FXAA_ARGS                                                           \
  const unsigned char *in, unsigned char *out, unsigned char *luma,            \
      bool luma_ready, const unsigned char *layer, int w, int h,               \
      size_t stride, int rx0, int ry0, int rx1, int ry1
void sc_render_fxaa_sse2(SC_FXAA_ARGS);
void sc_render_fxaa_avx2(SC_FXAA_ARGS);
void sc_render_fxaa_avx512(SC_FXAA_ARGS);

// --- text and images (font.c) ------------------------------------------------

enum { SC_GLYPH_W = 5, SC_GLYPH_H = 9, SC_GLYPH_ASCENT = 7 };

// The glyph for byte c (printable ASCII; anything else is a box): bit
// (4 - x) of row y is pixel (x, y), y = 0 the top row.
const unsigned char *sc_render_font_glyph(unsigned char c);

// Characters that a UTF-8 string shows (a multi-byte sequence shows as one
// box).
int sc_render_text_length(const char *s);

// Draws text into an RGB image (w x h, rows stride bytes apart) with its
// top-left corner at (x, y), each font pixel as a scale x scale square,
// clipped to the image.
void sc_render_draw_text(unsigned char *rgb, int w, int h, size_t stride,
                         int x, int y, int scale,
                         const unsigned char colour[3], const char *text);

// Blends a rectangle of colour over the image with opacity alpha (0..1).
void sc_render_fill_rect(unsigned char *rgb, int w, int h, size_t stride,
                         int x, int y, int rw, int rh,
                         const unsigned char colour[3], double alpha);

#endif
