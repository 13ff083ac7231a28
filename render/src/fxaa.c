// Edge anti-aliasing after drawing, in the manner of FXAA (T. Lottes,
// 2009; written here from the method's description): where the local luma
// contrast is high, find the edge's direction and its ends along it, and
// blend each pixel with its neighbour across the edge by how far the pixel
// is from the nearer end (a long, nearly straight edge gets the staircase
// smoothed); thin features that alias within a pixel get a blend by their
// contrast with the 3 x 3 mean. On the CPU: llvmpipe fills 4 samples a
// pixel (supersampling or MSAA) at about 15 ms a 1280 x 720 frame, this
// costs about 2 ms.
//
// Built three times (render/CMakeLists.txt): as itself, the x86-64
// baseline, and by fxaa_avx2.c and fxaa_avx512.c with their instruction
// sets, 2 times faster with AVX-512 on a car frame; the same IEEE float
// operations in each (no fused multiply-add), so the same bytes
// (render_ground_test). isa.c picks one.
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

// Contrast below max(kThresholdMin, brightest >> kThresholdShift) (of 255)
// is not an edge.
enum { kThresholdMin = 16, kThresholdShift = 2 };
static const float kSubpixel = 0.75f; // strength of the sub-pixel blend
// The walk along an edge looks at these distances [px] each way (longer
// strides further out, as FXAA's quality presets do).
static const int kStride[] = {1, 2, 3, 5, 8};
enum { kSteps = sizeof kStride / sizeof kStride[0], kSearch = 8 };
enum { kMaxWidth = 8192 }; // the renderer's largest image
// With OpenGL's layer given: an edge of the drawing has at least this
// range of its key (of 255) in the pixel's cross.
enum { kLayerEdge = 8 };

static inline int clampi(int v, int lo, int hi) {
  return v < lo ? lo : v > hi ? hi : v;
}

// Plain comparisons: fminf and fabsf may be library calls, which cost more
// than the rest of the test of a pixel.
static inline float min2(float a, float b) { return a < b ? a : b; }
static inline float max2(float a, float b) { return a > b ? a : b; }
static inline float absf(float a) { return a < 0.0f ? -a : a; }

// The range of the five values of a pixel's cross (centre, north, south,
// east, west).
static inline unsigned cross_range(unsigned m, unsigned nn, unsigned s,
                                   unsigned e, unsigned ww, unsigned *top) {
  unsigned lo = m < nn ? m : nn, hi = m > nn ? m : nn;
  lo = lo < s ? lo : s;
  hi = hi > s ? hi : s;
  lo = lo < e ? lo : e;
  hi = hi > e ? hi : e;
  lo = lo < ww ? lo : ww;
  hi = hi > ww ? hi : ww;
  *top = hi;
  return hi - lo;
}

// The pixels x0 <= x < x1 of row y (0 < y < h - 1, 0 < x0, x1 < w) whose
// contrast makes them candidates, as flags, and with `layer` only those
// where OpenGL's drawing has an edge too; plain integer loops the
// compiler vectorises.
static void candidates(const unsigned char *L, const unsigned char *layer,
                       int w, int y, int x0, int x1, unsigned char *flag) {
  const unsigned char *r0 = L + (size_t)(y - 1) * w, *r1 = r0 + w, *r2 = r1 + w;
  if (layer) {
    const unsigned char *d0 = layer + (size_t)(y - 1) * w, *d1 = d0 + w,
                        *d2 = d1 + w;
    for (int x = x0; x < x1; ++x) {
      unsigned top, hi;
      unsigned edge_drawn =
          cross_range(d1[x], d0[x], d2[x], d1[x + 1], d1[x - 1], &top) >=
          kLayerEdge;
      unsigned range =
          cross_range(r1[x], r0[x], r2[x], r1[x + 1], r1[x - 1], &hi);
      unsigned th = hi >> kThresholdShift;
      th = th > kThresholdMin ? th : kThresholdMin;
      flag[x] = (unsigned char)(edge_drawn & (range >= th));
    }
    return;
  }
  for (int x = x0; x < x1; ++x) {
    unsigned hi,
        range = cross_range(r1[x], r0[x], r2[x], r1[x + 1], r1[x - 1], &hi);
    unsigned th = hi >> kThresholdShift;
    th = th > kThresholdMin ? th : kThresholdMin;
    flag[x] = (unsigned char)(range >= th);
  }
}

#ifndef FXAA_KERNEL
#define FXAA_KERNEL sc_render_fxaa_sse2
#endif

// A blended pixel, kept until its row and the next are done (in place).
typedef struct Blend {
  int x;
  unsigned char rgb[3];
} Blend;

static void apply(unsigned char *out, size_t stride, int y, const Blend *b,
                  int n) {
  for (int k = 0; k < n; ++k)
    memcpy(out + (size_t)y * stride + 3 * (size_t)b[k].x, b[k].rgb, 3);
}

void FXAA_KERNEL(SC_FXAA_ARGS) {
  // In place (out == in), each row's blends are written once the next row
  // is done: until then the rows on either side read its pixels as they
  // were drawn.
  if (out != in)
    for (int y = 0; y < h; ++y)
      memcpy(out + (size_t)y * stride, in + (size_t)y * stride, (size_t)w * 3);
  // Pixels on the image's border are left as they are.
  int x0 = rx0 > 1 ? rx0 : 1, y0 = ry0 > 1 ? ry0 : 1;
  int x1 = rx1 < w - 1 ? rx1 : w - 1, y1 = ry1 < h - 1 ? ry1 : h - 1;
  if (x0 >= x1 || y0 >= y1)
    return;
  // Luma where the tests and the walks along edges read it.
  int lx0 = x0 - kSearch - 1, lx1 = x1 + kSearch + 1;
  int ly0 = y0 - kSearch - 1, ly1 = y1 + kSearch + 1;
  lx0 = lx0 < 0 ? 0 : lx0;
  ly0 = ly0 < 0 ? 0 : ly0;
  lx1 = lx1 > w ? w : lx1;
  ly1 = ly1 > h ? h : ly1;
  for (int y = ly0; y < ly1 && !luma_ready; ++y) {
    const unsigned char *p = in + (size_t)y * stride + (size_t)lx0 * 3;
    unsigned char *l = luma + (size_t)y * w;
    for (int x = lx0; x < lx1; ++x, p += 3)
      l[x] = (unsigned char)((77u * p[0] + 150u * p[1] + 29u * p[2]) >> 8);
  }
  unsigned char flag_row[kMaxWidth];
  unsigned char *flag = flag_row;
  Blend *pending[2] = {malloc(2 * sizeof(Blend) * (size_t)w), NULL};
  if (!pending[0])
    return; // (out of memory: the image as drawn)
  pending[1] = pending[0] + w;
  int npending[2] = {0, 0}, cur = 0;
  for (int y = y0; y < y1; ++y) {
    // row y - 2's blends: no row still to do reads them
    apply(out, stride, y - 2, pending[cur], npending[cur]);
    npending[cur] = 0;
    candidates(luma, layer, w, y, x0, x1, flag);
    for (int x = x0; x < x1; ++x) {
      // Most pixels are no candidates: skip eight flags at a time.
      uint64_t eight;
      if (x + 8 <= x1 && (memcpy(&eight, flag + x, 8), eight == 0)) {
        x += 7;
        continue;
      }
      if (!flag[x])
        continue;
      size_t i = (size_t)y * w + x;
      const unsigned char *c = in + (size_t)y * stride + 3 * (size_t)x;
      const unsigned char *L = luma;
      float m = L[i], nn = L[i - w], s = L[i + w], e = L[i + 1], ww = L[i - 1];
      float lo = min2(min2(min2(m, nn), min2(s, e)), ww);
      float hi = max2(max2(max2(m, nn), max2(s, e)), ww);
      float range = hi - lo;
      float nw = L[i - w - 1], ne = L[i - w + 1], sw = L[i + w - 1],
            se = L[i + w + 1];
      // Sub-pixel: contrast of the centre with its neighbourhood.
      float mean = (2.0f * (nn + s + e + ww) + nw + ne + sw + se) / 12.0f;
      float sub = min2(absf(mean - m) / range, 1.0f);
      sub = sub * sub * (3.0f - 2.0f * sub);
      sub = sub * sub * kSubpixel;
      // A horizontal edge has its luma change across rows.
      float horiz = absf(nw + sw - 2.0f * ww) + 2.0f * absf(nn + s - 2.0f * m) +
                    absf(ne + se - 2.0f * e);
      float vert = absf(nw + ne - 2.0f * nn) + 2.0f * absf(ww + e - 2.0f * m) +
                   absf(sw + se - 2.0f * s);
      bool horizontal = horiz >= vert;
      float g1 = (horizontal ? nn : ww) - m, g2 = (horizontal ? s : e) - m;
      bool first = absf(g1) >= absf(g2);
      // The neighbour across the edge: a step of one row or column.
      int across = horizontal ? (first ? -w : w) : (first ? -1 : 1);
      float other = first ? m + g1 : m + g2;
      float edge = 0.5f * (m + other);
      float scaled = 0.25f * max2(absf(g1), absf(g2));
      // Walk along the edge both ways: the edge's luma is the mean of the
      // pixel row (or column) and the one across; it ends where that mean
      // leaves the edge's value.
      int along = horizontal ? 1 : w;
      int pos = horizontal ? x : y, limit = horizontal ? w - 1 : h - 1;
      int dist[2] = {kSearch + 1, kSearch + 1};
      float end_luma[2] = {edge, edge};
      for (int dir = 0; dir < 2; ++dir) {
        int sign = dir ? 1 : -1;
        for (int step = 0; step < kSteps; ++step) {
          int k = kStride[step];
          int q = pos + sign * k;
          if (q < 0 || q > limit)
            break;
          size_t j = i + (ptrdiff_t)(sign * k) * along;
          float v = 0.5f * ((float)L[j] + (float)L[(ptrdiff_t)j + across]);
          if (absf(v - edge) >= scaled) {
            dist[dir] = k;
            end_luma[dir] = v;
            break;
          }
        }
      }
      int near = dist[0] <= dist[1] ? 0 : 1;
      float len = (float)(dist[0] + dist[1]);
      // Blend only towards the end whose luma lies on the other side of
      // the edge's value from the centre (the staircase step there).
      bool centre_darker = m < edge;
      bool good = (end_luma[near] - edge < 0.0f) != centre_darker &&
                  dist[near] <= kSearch;
      float blend = good ? 0.5f - (float)dist[near] / len : 0.0f;
      blend = max2(blend, sub);
      if (!(blend > 0.0f))
        continue;
      // (its pixel: `across` rows or columns of the image's)
      ptrdiff_t step = horizontal ? (ptrdiff_t)stride : 3;
      const unsigned char *a = c + (across < 0 ? -step : step);
      int f = clampi((int)(blend * 256.0f + 0.5f), 0, 256);
      Blend *b = &pending[cur][npending[cur]++];
      b->x = x;
      for (int k = 0; k < 3; ++k)
        b->rgb[k] = (unsigned char)((c[k] * (256 - f) + a[k] * f + 128) >> 8);
    }
    cur ^= 1; // the row's blends wait while the next row is done
  }
  // the last two rows' (the older first)
  apply(out, stride, y1 - 2, pending[cur], npending[cur]);
  apply(out, stride, y1 - 1, pending[cur ^ 1], npending[cur ^ 1]);
  free(pending[0]);
}
