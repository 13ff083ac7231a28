// The ground's pixel kernel (ground.c), one source compiled three times:
// ground_row_sse2.c (the x86-64 baseline, and every other machine),
// ground_row_avx2.c and ground_row_avx512.c, each with its instruction
// set; ground.c picks the best the CPU has. The operations are the same
// IEEE ones in each (no fused multiply-add: C11's contraction is off, and
// the files say -ffp-contract=off), so every variant gives the same bytes;
// render_ground_test checks it. The files are compiled with
// -fno-trapping-math, which lets the compiler turn the selections into
// blends, and -ffinite-math-only -fno-signed-zeros, which lets it make
// the clamps and maxima single min and max instructions (-13 % of the
// kernel's time): neither changes a result, as no NaN is made (a ray
// nearly parallel to the ground is divided by -1 instead: no inf depth;
// an inf rate is only compared) and no zero's sign is looked at.
//
// A row a chunk at a time: the ground's colours (floats), then composited
// under the drawing (bytes), each loop vectorised at its own width over
// colours that stay in the first cache (one loop of both vectorised badly:
// docs/render.md, session 9).
//
// Include with GROUND_ROW defined as the function's name.
#include <stdint.h>

#include "render_internal.h"

// Each case below its own loop, the output's layout a constant in it:
// the compiler must inline (it would rather not, the loop being long).
#if defined(__GNUC__)
#define GROUND_INLINE static inline __attribute__((always_inline))
#else
#define GROUND_INLINE static inline
#endif

// floor(v), exact: SSE4.1's roundps where the file is compiled for it
// (AVX2, AVX-512), else for |v| < 2^31 in operations that SSE2 vectorises
// (no libm call); the callers keep |v| below 1e9 + 1.
static inline float floor_fast(float v) {
#ifdef __SSE4_1__
  return __builtin_floorf(v);
#else
  float t = (float)(int32_t)v;
  return t > v ? t - 1.0f : t;
#endif
}

static inline float clamp01(float v) {
  return v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v;
}

static inline float absf(float v) { return __builtin_fabsf(v); }

static inline float mixf(float a, float b, float t) { return a + (b - a) * t; }

// 1 - smoothstep(half - w/2, half + w/2, d): the line's coverage at a
// distance d from its middle, w the cell's rate per pixel; iw = 1 / w.
static inline float line_cover(float half, float iw, float d) {
  float t = clamp01((d - half) * iw + 0.5f);
  return 1.0f - t * t * (3.0f - 2.0f * t);
}

// Where the output goes (ground.c): into the drawing (RGBA, alpha 1), into
// an RGB row, or into an RGB row with fxaa's luma and the drawing's key.
enum { kIntoDrawing, kIntoRgb, kIntoRgbLumaLayer };

// The ground colour g (0..255, +0.5 folded in: the constants are scaled,
// ground.c) under the drawn pixel d (premultiplied RGBA, NULL: nothing
// drawn): d + (1 - alpha) g, rounded (t + t / 256) / 256 with t = x + 128,
// which is x / 255 rounded for 0 <= x <= 65535.
GROUND_INLINE void put(const unsigned char *d, float gr_f, float gg_f,
                       float gb_f, unsigned char *out, unsigned char *luma,
                       unsigned char *layer, int x, int mode) {
  uint32_t gr = (uint32_t)gr_f, gg = (uint32_t)gg_f, gb = (uint32_t)gb_f;
  uint32_t r = gr, g = gg, b = gb;
  if (d) {
    uint32_t rest = 255u - d[4 * x + 3];
    uint32_t tr = rest * gr + 128u, tg = rest * gg + 128u,
             tb = rest * gb + 128u;
    r = d[4 * x + 0] + ((tr + (tr >> 8)) >> 8);
    g = d[4 * x + 1] + ((tg + (tg >> 8)) >> 8);
    b = d[4 * x + 2] + ((tb + (tb >> 8)) >> 8);
  }
  r = r < 255u ? r : 255u;
  g = g < 255u ? g : 255u;
  b = b < 255u ? b : 255u;
  int step = mode == kIntoDrawing ? 4 : 3;
  out[step * x + 0] = (unsigned char)r;
  out[step * x + 1] = (unsigned char)g;
  out[step * x + 2] = (unsigned char)b;
  if (mode == kIntoDrawing)
    out[4 * x + 3] = 255;
  if (mode == kIntoRgbLumaLayer) {
    luma[x] = (unsigned char)((77u * r + 150u * g + 29u * b) >> 8);
    unsigned k = 0;
    if (d)
      k = (d[4 * x + 3] +
           ((77u * d[4 * x] + 150u * d[4 * x + 1] + 29u * d[4 * x + 2]) >>
            8) + 1u) >> 1;
    layer[x] = (unsigned char)k;
  }
}

// The cells' rates per pixel (sc_ground_rates), kept finite and positive
// where the ray misses (hit 0): that pixel is the fog's whatever they are.
GROUND_INLINE void rates(const scGroundConsts *c, float t, float lx, float ly,
                         int hit, float *wcx, float *wcy) {
  float wx, wy;
  sc_ground_rates(c, t, lx, ly, &wx, &wy);
  *wcx = hit & (wx > 1e-12f) & (wx < 1e6f) ? wx : 1e-12f;
  *wcy = hit & (wy > 1e-12f) & (wy < 1e6f) ? wy : 1e-12f;
}

// At the cell coordinates ux, uy: the grid lines' coverage (a line along y
// softened by the rate along x, and the other way) and whether the cell is
// a dark one (1) or a light one (0; a float: the mix that uses it is
// faster than a selection).
GROUND_INLINE void lines_and_cell(const scGroundConsts *c, float ux, float uy,
                                  float wcx, float wcy, float *line,
                                  float *odd) {
  float ax = ux + 0.5f, ay = uy + 0.5f;
  float onx =
      line_cover(c->half, 1.0f / wcx, absf(ax - floor_fast(ax) - 0.5f));
  float ony =
      line_cover(c->half, 1.0f / wcy, absf(ay - floor_fast(ay) - 0.5f));
  *line = onx > ony ? onx : ony;
  int32_t kx = (int32_t)floor_fast(ux), ky = (int32_t)floor_fast(uy);
  *odd = (float)((kx + ky + c->parity) & 1);
}

// The ground's colours (0..255, 0.5 added) of n pixels of a row from x0
// on, the ray D0 + x DX.
GROUND_INLINE void colours(const scGroundConsts *c, float d0x, float d0y,
                           float nd0, int x0, int n, float *restrict out_r,
                           float *restrict out_g, float *restrict out_b) {
  for (int x = 0; x < n; ++x) {
    float fx = (float)(x0 + x);
    float dirx = d0x + fx * c->dxx, diry = d0y + fx * c->dxy;
    float nd = nd0 + fx * c->ndx; // n . ray: negative towards the ground
    int down = nd < -1e-20f; // else far beyond the fog's end, if at all
    float t = c->k / (down ? nd : -1.0f); // the depth of the hit [m]
    float lx = t * dirx, ly = t * diry; // the hit from the eye [m]
    float px = c->ex + lx, py = c->ey + ly;
    // (& rather than &&: no branch, so that the loop vectorises; extent_m
    // keeps the cells' coordinates below 1e9, ground.c)
    int hit = down & (t >= c->near_m) & (t < c->fog_end_m) &
              (absf(px) <= c->extent_m) & (absf(py) <= c->extent_m);
    float wcx, wcy, line, odd;
    rates(c, t, lx, ly, hit, &wcx, &wcy);
    float ux = hit ? px * c->icg + c->offx : 0.0f;
    float uy = hit ? py * c->ig + c->offy : 0.0f;
    lines_and_cell(c, ux, uy, wcx, wcy, &line, &odd);
    float fade = clamp01(3.0f * (wcx > wcy ? wcx : wcy) - 0.5f);
    float fog = hit ? clamp01((c->fog_end_m - t) * c->inv_fog_m) : 0.0f;
    float r = mixf(mixf(mixf(c->L[0], c->K[0], odd), c->N[0], line), c->mean[0],
                   fade);
    float g = mixf(mixf(mixf(c->L[1], c->K[1], odd), c->N[1], line), c->mean[1],
                   fade);
    float b = mixf(mixf(mixf(c->L[2], c->K[2], odd), c->N[2], line), c->mean[2],
                   fade);
    out_r[x] = mixf(c->F[0], r, fog);
    out_g[x] = mixf(c->F[1], g, fog);
    out_b[x] = mixf(c->F[2], b, fog);
  }
}

// colours() for a row where every pixel meets the ground, nearer than
// the fog's start and where the cells are large (ground.c checks it: a
// level camera over flat ground, n . ray the same along the row): the
// depth t the row's, no fog, no fade to the lines' mean.
GROUND_INLINE void colours_near(const scGroundConsts *c, float d0x, float d0y,
                                float t, int x0, int n, float *restrict out_r,
                                float *restrict out_g, float *restrict out_b) {
  for (int x = 0; x < n; ++x) {
    float fx = (float)(x0 + x);
    float dirx = d0x + fx * c->dxx, diry = d0y + fx * c->dxy;
    float lx = t * dirx, ly = t * diry; // the hit from the eye [m]
    float wcx, wcy, line, odd;
    rates(c, t, lx, ly, 1, &wcx, &wcy);
    lines_and_cell(c, (c->ex + lx) * c->icg + c->offx,
                   (c->ey + ly) * c->ig + c->offy, wcx, wcy, &line, &odd);
    out_r[x] = mixf(mixf(c->L[0], c->K[0], odd), c->N[0], line);
    out_g[x] = mixf(mixf(c->L[1], c->K[1], odd), c->N[1], line);
    out_b[x] = mixf(mixf(c->L[2], c->K[2], odd), c->N[2], line);
  }
}

// A chunk's colours, then composited: two loops, each vectorised at its
// own width (floats, bytes), over colours that stay in the first cache.
enum { kChunk = 256 };

// n pixels of a row from x0 on: the ground's colour (its kind: ground.c)
// under the drawing.
GROUND_INLINE void row(const scGroundConsts *c, float d0x, float d0y,
                       float nd0, int x0, int n, const unsigned char *rgba,
                       unsigned char *out, unsigned char *restrict luma,
                       unsigned char *restrict layer, int mode, int kind) {
  // A copy: its members load once, outside the loops, not under a mask.
  const scGroundConsts local = *c;
  c = &local;
  if (kind == SC_GROUND_SKY) {
    for (int x = 0; x < n; ++x)
      put(rgba, c->F[0], c->F[1], c->F[2], out, luma, layer, x, mode);
    return;
  }
  float col[3][kChunk];
  int step = mode == kIntoDrawing ? 4 : 3;
  for (int s = 0; s < n; s += kChunk) {
    int m = n - s < kChunk ? n - s : kChunk;
    if (kind == SC_GROUND_NEAR)
      colours_near(c, d0x, d0y, c->k / nd0, x0 + s, m, col[0], col[1],
                   col[2]);
    else
      colours(c, d0x, d0y, nd0, x0 + s, m, col[0], col[1], col[2]);
    const unsigned char *d = rgba ? rgba + 4 * s : NULL;
    unsigned char *o = out + step * s;
    unsigned char *lu = luma ? luma + s : NULL, *la = layer ? layer + s : NULL;
    for (int x = 0; x < m; ++x)
      put(d, col[0][x], col[1][x], col[2][x], o, lu, la, x, mode);
  }
}

// Each case its own loop, what it reads and writes known in it.
#define ROW_KIND(MODE, LUMA, LAYER, KIND)                                      \
  do {                                                                         \
    if (rgba)                                                                  \
      row(c, d0x, d0y, nd0, x0, n, rgba, out, LUMA, LAYER, MODE, KIND);        \
    else                                                                       \
      row(c, d0x, d0y, nd0, x0, n, NULL, out, LUMA, LAYER, MODE, KIND);        \
  } while (0)
#define ROW_CASE(MODE, LUMA, LAYER)                                            \
  do {                                                                         \
    if (kind == SC_GROUND_SKY)                                                 \
      ROW_KIND(MODE, LUMA, LAYER, SC_GROUND_SKY);                              \
    else if (kind == SC_GROUND_NEAR)                                           \
      ROW_KIND(MODE, LUMA, LAYER, SC_GROUND_NEAR);                             \
    else                                                                       \
      ROW_KIND(MODE, LUMA, LAYER, SC_GROUND_ANY);                              \
  } while (0)

void GROUND_ROW(SC_GROUND_ROW_ARGS) {
  if (out_step == 4)
    ROW_CASE(kIntoDrawing, NULL, NULL);
  else if (luma && layer)
    ROW_CASE(kIntoRgbLumaLayer, luma, layer);
  else
    ROW_CASE(kIntoRgb, NULL, NULL);
}
#undef ROW_CASE
#undef ROW_KIND
#undef GROUND_INLINE
