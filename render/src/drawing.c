// A frame's finishing on the CPU, after OpenGL drew it (renderer.c): the
// ground composited under the drawing (ground.c), the downsampling of a
// supersampled drawing, the edge anti-aliasing (fxaa.c) and the overlay's
// text. It needs no OpenGL. (Done on another thread than the drawing, for
// a run's frames, it cost more CPU and no wall time: docs/render.md.)
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

// Box filter of the S x S blocks of the RGBA drawing (all of it: bottom
// row first) into the RGB image (top row first); S is a constant in each
// copy, so that the division is a multiply.
#define DOWNSAMPLE(S)                                                          \
  static void downsample_##S(const scRenderDrawing *d, unsigned char *dst,    \
                             size_t stride) {                                  \
    int w = d->width, h = d->height, rw = w * S, rh = h * S;                   \
    for (int y = 0; y < h; ++y) {                                              \
      unsigned char *out = dst + (size_t)y * stride;                           \
      const unsigned char *row =                                               \
          d->rgba + (size_t)(rh - (y + 1) * S) * rw * 4;                       \
      for (int x = 0; x < w; ++x) {                                            \
        unsigned s0 = 0, s1 = 0, s2 = 0;                                       \
        for (int dy = 0; dy < S; ++dy) {                                       \
          const unsigned char *p = row + ((size_t)dy * rw + x * S) * 4;        \
          for (int dx = 0; dx < S; ++dx, p += 4) {                             \
            s0 += p[0];                                                        \
            s1 += p[1];                                                        \
            s2 += p[2];                                                        \
          }                                                                    \
        }                                                                      \
        out[3 * x + 0] = (unsigned char)((s0 + S * S / 2) / (S * S));          \
        out[3 * x + 1] = (unsigned char)((s1 + S * S / 2) / (S * S));          \
        out[3 * x + 2] = (unsigned char)((s2 + S * S / 2) / (S * S));          \
      }                                                                        \
    }                                                                          \
  }
DOWNSAMPLE(1)
DOWNSAMPLE(2)
DOWNSAMPLE(3)
DOWNSAMPLE(4)
#undef DOWNSAMPLE

static void downsample(const scRenderDrawing *d, unsigned char *dst,
                       size_t stride) {
  switch (d->supersample) {
  case 1:
    downsample_1(d, dst, stride);
    break;
  case 2:
    downsample_2(d, dst, stride);
    break;
  case 3:
    downsample_3(d, dst, stride);
    break;
  default:
    downsample_4(d, dst, stride);
    break;
  }
}

// The overlay's lines in a translucent panel, top left.
static void draw_text(const scRenderDrawing *d, unsigned char *image,
                      size_t stride) {
  int n = d->nline;
  if (n == 0)
    return;
  int w = d->width, h = d->height;
  int scale = (int)floor(h / 360.0 + 0.5);
  if (scale < 1)
    scale = 1;
  int cw = (SC_GLYPH_W + 1) * scale, lh = (SC_GLYPH_H + 3) * scale;
  int pad = 4 * scale, margin = 6 * scale;
  int longest = 0;
  for (int i = 0; i < n; ++i) {
    int len = sc_render_text_length(d->lines[i]);
    if (len > longest)
      longest = len;
  }
  static const unsigned char panel[3] = {16, 18, 22}, ink[3] = {242, 242, 242};
  sc_render_fill_rect(image, w, h, stride, margin, margin,
                      longest * cw - scale + 2 * pad,
                      n * lh - 3 * scale + 2 * pad, panel, 0.6);
  for (int i = 0; i < n; ++i)
    sc_render_draw_text(image, w, h, stride, margin + pad,
                        margin + pad + i * lh, scale, ink, d->lines[i]);
}

bool sc_render_drawing_finish(const scRenderDrawing *d, unsigned char *rgb,
                              size_t stride, scError *err) {
  // Drawn at the image's size, the ground goes straight into the RGB image
  // (no downsampling to do); supersampled, into the drawing.
  bool direct = d->cpu_ground && d->supersample == 1;
  int rw = d->width * d->supersample, rh = d->height * d->supersample;
  if (d->cpu_ground &&
      !sc_render_ground_under(d->rgba, d->stride, d->part, direct ? rgb : NULL,
                              stride, direct && d->fxaa ? d->luma : NULL,
                              direct && d->fxaa ? d->layer : NULL, rw, rh,
                              &d->ground, &d->view, &d->look, SC_ISA_BEST)) {
    sc_error_set(err, "render: the ground cannot be drawn (out of memory, "
                      "or the target too far out for its grid)");
    return false;
  }
  if (!direct)
    downsample(d, rgb, stride);
  if (d->fxaa) {
    // in place: the image as drawn is read until each row's blends land
    const int *q = d->fxaa_rect;
    sc_render_fxaa(rgb, rgb, d->luma, direct, direct ? d->layer : NULL,
                   d->width, d->height, stride, q[0], q[1], q[2], q[3]);
  }
  draw_text(d, rgb, stride);
  return true;
}
