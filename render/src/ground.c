// The ground drawn on the CPU, under what OpenGL drew (docs/render.md):
// the checker, lines, fade and fog of the ground's fragment shader in
// renderer.c, evaluated at the point where each pixel's ray meets the
// ground plane, and composited under the drawing (premultiplied RGBA: the
// drawn colour plus (1 - alpha) times the ground's). llvmpipe spent about
// 8.7 ms of a 1280 x 720 frame of the car on the shader's pixels (one
// raster thread); the kernel (ground_row.h) takes 1.4 ms with AVX-512,
// 2.5 with AVX2, 6.9 with SSE2 alone (docs/render.md, session 9).
#include <math.h>
#include <stdint.h>

#include "render_internal.h"

static inline float mixf(float a, float b, float t) { return a + (b - a) * t; }

typedef void (*RowKernel)(SC_GROUND_ROW_ARGS);

static RowKernel kernel(int isa) {
  if (isa == SC_ISA_BEST)
    isa = sc_render_isa_best();
  if (!sc_render_isa_has(isa))
    return NULL;
#ifdef SIDCAR_RENDER_X86
  if (isa == SC_ISA_AVX512)
    return sc_render_ground_row_avx512;
  if (isa == SC_ISA_AVX2)
    return sc_render_ground_row_avx2;
#endif
  return sc_render_ground_row_sse2;
}

// What the row of rw pixels, the ray D0 + x DX, sees (SC_GROUND_*): the
// sky (n . ray, linear along the row, not negative at either end), or,
// with n . ray the same along it (a level camera over flat ground), only
// ground nearer than the fog's start and cells large enough that their
// lines do not fade (the rates along the row are convex: their largest at
// an end), well inside the ground's extent; else anything.
static int row_kind(const scGroundConsts *c, float d0x, float d0y, float nd0,
                    int rw) {
  float nd1 = nd0 + (float)(rw - 1) * c->ndx;
  if (nd0 >= 0.0f && nd1 >= 0.0f)
    return SC_GROUND_SKY;
  if (c->ndx != 0.0f || !(nd0 < -1e-20f))
    return SC_GROUND_ANY;
  float t = c->k / nd0;
  if (!(t >= c->near_m) || !((c->fog_end_m - t) * c->inv_fog_m >= 1.0f))
    return SC_GROUND_ANY;
  for (int end = 0; end < 2; ++end) {
    float fx = end ? (float)(rw - 1) : 0.0f;
    float lx = t * (d0x + fx * c->dxx), ly = t * (d0y + fx * c->dxy), wx, wy;
    sc_ground_rates(c, t, lx, ly, &wx, &wy);
    if (!(fabsf(c->ex + lx) <= 0.99f * c->extent_m &&
          fabsf(c->ey + ly) <= 0.99f * c->extent_m && wx <= 0.16f &&
          wy <= 0.16f)) // (fade: 3 w - 0.5 <= 0)
      return SC_GROUND_ANY;
  }
  return SC_GROUND_NEAR;
}

bool sc_render_ground_under(unsigned char *rgba, int stride,
                            const int drawn[4], unsigned char *rgb,
                            size_t rgb_stride, unsigned char *luma,
                            unsigned char *layer, int rw, int rh,
                            const scRenderGround *g, const scRenderView *v,
                            const scGroundLook *look, int isa) {
  RowKernel row_kernel = kernel(isa);
  if (!row_kernel || (rgb && (luma == NULL) != (layer == NULL)))
    return false;
  int dx0 = 0, dy0 = 0, dx1 = rw, dy1 = rh; // where rgba holds a drawing
  if (drawn) {
    dx0 = drawn[0];
    dy0 = drawn[1];
    dx1 = drawn[2];
    dy1 = drawn[3];
  }
  if (dx0 < 0 || dy0 < 0 || dx1 > rw || dy1 > rh || dx0 > dx1 || dy0 > dy1 ||
      stride < dx1 - dx0 || (!rgb && (dx0 > 0 || dy0 > 0 || dx1 < rw ||
                                      dy1 < rh)))
    return false; // (into the drawing: it must be all of it)
  double view[16], proj[16];
  sc_render_view_matrices(v, view, proj);
  double tx = v->target[0], ty = v->target[1];
  double X[3], Y[3], Z[3]; // the eye's axes in the world (Z backwards)
  for (int i = 0; i < 3; ++i) {
    X[i] = view[i * 4 + 0];
    Y[i] = view[i * 4 + 1];
    Z[i] = view[i * 4 + 2];
  }
  double e[3] = {v->eye[0] - tx, v->eye[1] - ty, v->eye[2]};
  // The plane z = h + x tan(slope): n.p = h cos with n = (-sin, 0, cos).
  double sn = sin(g->slope_rad), cs = cos(g->slope_rad);
  double n[3] = {-sn, 0.0, cs};
  double d0 = g->height_m * cs + sn * tx;
  double k = d0 - (n[0] * e[0] + n[2] * e[2]);
  // Cells: (x / cos / grid, y / grid), the shader's texture coordinates;
  // the target's cell split into whole cells (their parity) and a fraction.
  double icg = 1.0 / (cs * look->grid_m), ig = 1.0 / look->grid_m;
  double cx = tx * icg, cy = ty * ig, wx = floor(cx), wy = floor(cy);
  if (!(k < 0.0) || !(fabs(wx) < 1e15 && fabs(wy) < 1e15))
    return false;
  // The ray through pixel (x, row), the bottom row first: DB + x DX + row
  // DY (its centre at x + 0.5, row + 0.5).
  double DX[3], DY[3], DB[3];
  for (int i = 0; i < 3; ++i) {
    DX[i] = X[i] * 2.0 / (rw * proj[0]);
    DY[i] = Y[i] * 2.0 / (rh * proj[5]);
    DB[i] = X[i] * (1.0 / rw - 1.0) / proj[0] + Y[i] * (1.0 / rh - 1.0) / proj[5] -
            Z[i];
  }
  double ndx = n[0] * DX[0] + n[2] * DX[2], ndy = n[0] * DY[0] + n[2] * DY[2];
  scGroundConsts c = {
      .ex = (float)e[0], .ey = (float)e[1],
      .dxx = (float)DX[0], .dxy = (float)DX[1],
      .dyx = (float)DY[0], .dyy = (float)DY[1],
      .ndx = (float)ndx, .k = (float)k,
      .cx1 = (float)(ndx / k), .cy1 = (float)(ndy / k),
      .icg = (float)icg, .ig = (float)ig,
      .offx = (float)(cx - wx), .offy = (float)(cy - wy),
      .parity = (int)(((long long)wx + (long long)wy) & 1),
      .half = look->line_half,
      .near_m = (float)v->near_m,
      // no farther than the cells' coordinates stay below 1e9 (the
      // kernel's floor and conversion to int need it)
      .extent_m = (float)fmin(v->far_m / 1.5, 0.999e9 / fmax(icg, ig)),
      .fog_end_m = (float)look->fog_end_m,
      .inv_fog_m = (float)(1.0 / (look->fog_end_m - look->fog_start_m)),
  };
  // The colours 0..255, 0.5 added: the kernel's conversion to bytes
  // rounds by truncating (the mixes are affine: the 0.5 passes through).
  for (int i = 0; i < 3; ++i) {
    float mean = mixf(0.5f * (look->light_cell[i] + look->dark_cell[i]),
                      look->line_colour[i], 4.0f * c.half);
    c.L[i] = look->light_cell[i] * 255.0f + 0.5f;
    c.K[i] = look->dark_cell[i] * 255.0f + 0.5f;
    c.N[i] = look->line_colour[i] * 255.0f + 0.5f;
    c.F[i] = look->fog_colour[i] * 255.0f + 0.5f;
    c.mean[i] = mean * 255.0f + 0.5f;
  }
  for (int row = 0; row < rh; ++row) {
    double D0[3];
    for (int i = 0; i < 3; ++i)
      D0[i] = DB[i] + row * DY[i];
    float nd0 = (float)(n[0] * D0[0] + n[2] * D0[2]);
    int kind = row_kind(&c, (float)D0[0], (float)D0[1], nd0, rw);
    size_t top = (size_t)(rh - 1 - row) * rw; // the row's, top first
    bool drawn_row = row >= dy0 && row < dy1 && dx0 < dx1;
    // the drawing's row from its pixel dx0 on
    unsigned char *in =
        drawn_row ? rgba + (size_t)(row - dy0) * stride * 4 : NULL;
    unsigned char *out = rgb ? rgb + (size_t)(rh - 1 - row) * rgb_stride
                             : in; // (into it: all drawn)
    unsigned char *lu = rgb && luma ? luma + top : NULL;
    unsigned char *la = rgb && layer ? layer + top : NULL;
    int step = rgb ? 3 : 4;
    // the row in up to three parts: nothing drawn, drawn, nothing drawn
    int cut[4] = {0, 0, rw, rw};
    if (drawn_row) {
      cut[1] = dx0;
      cut[2] = dx1;
    }
    for (int p = 0; p < 3; ++p) {
      int x0 = cut[p], nx = cut[p + 1] - cut[p];
      if (nx > 0)
        row_kernel(&c, (float)D0[0], (float)D0[1], nd0, x0, nx, kind,
                   p == 1 ? in : NULL, out + step * x0, step,
                   lu ? lu + x0 : NULL, la ? la + x0 : NULL);
    }
  }
  return true;
}
