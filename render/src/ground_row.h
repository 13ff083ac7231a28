// The ground's pixel kernel (ground.c), one source compiled three times:
// ground_row_sse2.c (the x86-64 baseline, and every other machine),
// ground_row_avx2.c and ground_row_avx512.c, each with its instruction
// set; ground.c picks the best the CPU has. The operations are the same
// IEEE ones in each (no fused multiply-add: C11's contraction is off, and
// the files say -ffp-contract=off), so every variant gives the same bytes;
// render_ground_test checks it. The files are compiled with
// -fno-trapping-math, which lets the compiler turn the selections into
// blends (it changes no result).
//
// Include with GROUND_ROW and GROUND_UNDER defined as the functions' names.
#include <stdint.h>

#include "render_internal.h"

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

static inline float absf(float v) { return v < 0.0f ? -v : v; }

static inline float mixf(float a, float b, float t) { return a + (b - a) * t; }

// 1 - smoothstep(half - w/2, half + w/2, d): the line's coverage at a
// distance d from its middle, w the cell's rate per pixel; iw = 1 / w.
static inline float line_cover(float half, float iw, float d) {
  float t = clamp01((d - half) * iw + 0.5f);
  return 1.0f - t * t * (3.0f - 2.0f * t);
}

// One row of ground colours (0..1) for the ray D0 + x DX, x = 0 .. w-1.
void GROUND_ROW(SC_GROUND_ROW_ARGS) {
  // A copy: its members load once, outside the loop, not under a mask.
  const scGroundConsts local = *c;
  c = &local;
  for (int x = 0; x < w; ++x) {
    float fx = (float)x;
    float dirx = d0x + fx * c->dxx, diry = d0y + fx * c->dxy;
    float nd = nd0 + fx * c->ndx; // n . ray: negative towards the ground
    float t = c->k / nd;          // the depth of the hit [m]
    float lx = t * dirx, ly = t * diry; // the hit from the eye [m]
    float px = c->ex + lx, py = c->ey + ly;
    // (& rather than &&: no branch, so that the loop vectorises)
    int hit = (nd < 0.0f) & (t >= c->near_m) & (t < c->fog_end_m) &
              (absf(px) <= c->extent_m) & (absf(py) <= c->extent_m) &
              (absf(px * c->icg) < 1e9f) & (absf(py * c->ig) < 1e9f);
    // The cell's rate per pixel (the shader's fwidth): with t = k / nd,
    // d(hit) = t (dD - (n.dD / k) (hit - eye)) along a row and a column.
    float wcx = t * (absf(c->dxx - c->cx1 * lx) + absf(c->dyx - c->cy1 * lx)) *
                c->icg;
    float wcy = t * (absf(c->dxy - c->cx1 * ly) + absf(c->dyy - c->cy1 * ly)) *
                c->ig;
    wcx = hit & (wcx > 1e-12f) & (wcx < 1e6f) ? wcx : 1e-12f;
    wcy = hit & (wcy > 1e-12f) & (wcy < 1e6f) ? wcy : 1e-12f;
    float inv = 1.0f / (wcx * wcy);
    float ux = hit ? px * c->icg + c->offx : 0.0f;
    float uy = hit ? py * c->ig + c->offy : 0.0f;
    float ax = ux + 0.5f, ay = uy + 0.5f;
    float onx = line_cover(c->half, wcy * inv, absf(ax - floor_fast(ax) - 0.5f));
    float ony = line_cover(c->half, wcx * inv, absf(ay - floor_fast(ay) - 0.5f));
    float line = onx > ony ? onx : ony;
    int32_t kx = (int32_t)floor_fast(ux), ky = (int32_t)floor_fast(uy);
    float odd = (float)((kx + ky + c->parity) & 1);
    float fade = clamp01(3.0f * (wcx > wcy ? wcx : wcy) - 0.5f);
    float fog = hit ? clamp01((c->fog_end_m - t) * c->inv_fog_m) : 0.0f;
    float r = mixf(mixf(mixf(c->L[0], c->K[0], odd), c->N[0], line),
                   c->mean[0], fade);
    float g = mixf(mixf(mixf(c->L[1], c->K[1], odd), c->N[1], line),
                   c->mean[1], fade);
    float b = mixf(mixf(mixf(c->L[2], c->K[2], odd), c->N[2], line),
                   c->mean[2], fade);
    out_r[x] = mixf(c->F[0], r, fog);
    out_g[x] = mixf(c->F[1], g, fog);
    out_b[x] = mixf(c->F[2], b, fog);
  }
}

// The row composited under a drawn row of RGBA (premultiplied): colour +
// (1 - alpha) ground, rounded (t + t / 256) / 256 with t = x + 128, which
// is x / 255 rounded for 0 <= x <= 65535; into `out`, RGBA with alpha 1
// (step 4: may be the drawing itself) or RGB (step 3), and with RGB its
// luma for fxaa, as fxaa.c computes it, where `luma` is not NULL.
static inline void under(const unsigned char *rgba, const float *restrict col_r,
                         const float *restrict col_g,
                         const float *restrict col_b, unsigned char *out,
                         unsigned char *restrict luma,
                         unsigned char *restrict layer, int w, int step) {
  for (int x = 0; x < w; ++x) {
    uint32_t rest = 255u - rgba[4 * x + 3];
    uint32_t gr = (uint32_t)(col_r[x] * 255.0f + 0.5f);
    uint32_t gg = (uint32_t)(col_g[x] * 255.0f + 0.5f);
    uint32_t gb = (uint32_t)(col_b[x] * 255.0f + 0.5f);
    uint32_t tr = rest * gr + 128u, tg = rest * gg + 128u, tb = rest * gb + 128u;
    uint32_t r = rgba[4 * x + 0] + ((tr + (tr >> 8)) >> 8);
    uint32_t g = rgba[4 * x + 1] + ((tg + (tg >> 8)) >> 8);
    uint32_t b = rgba[4 * x + 2] + ((tb + (tb >> 8)) >> 8);
    r = r < 255u ? r : 255u;
    g = g < 255u ? g : 255u;
    b = b < 255u ? b : 255u;
    out[step * x + 0] = (unsigned char)r;
    out[step * x + 1] = (unsigned char)g;
    out[step * x + 2] = (unsigned char)b;
    if (step == 4)
      out[4 * x + 3] = 255;
    else if (luma)
      luma[x] = (unsigned char)((77u * r + 150u * g + 29u * b) >> 8);
    if (step == 3 && layer) {
      unsigned d = (77u * rgba[4 * x] + 150u * rgba[4 * x + 1] +
                    29u * rgba[4 * x + 2]) >> 8;
      layer[x] = (unsigned char)((rgba[4 * x + 3] + d + 1u) >> 1);
    }
  }
}

void GROUND_UNDER(SC_GROUND_UNDER_ARGS) {
  if (rgb && luma && layer)
    under(rgba, col_r, col_g, col_b, rgb, luma, layer, w, 3);
  else if (rgb && luma)
    under(rgba, col_r, col_g, col_b, rgb, luma, NULL, w, 3);
  else if (rgb)
    under(rgba, col_r, col_g, col_b, rgb, NULL, NULL, w, 3);
  else
    under(rgba, col_r, col_g, col_b, rgba, NULL, NULL, w, 4);
}
