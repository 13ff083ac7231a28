// The ground drawn on the CPU under the drawing (render/src/ground.c)
// against the reference, llvmpipe's fragment shader
// (scRendererDef.ground_shader): the same picture; its kernels for each
// instruction set give the same bytes, and so do fxaa's; a camera below
// the ground gets the shader.
#include <stdint.h>
#include <stdlib.h>

#include "fixtures.h"
#include "render_internal.h"
#include "sidcar/render.h"
#include "test.h"

enum { kW = 640, kH = 360, kRow = 3 * kW }; // kRow: an image row [bytes]

static scRenderer *make(bool shader, bool fxaa) {
  scRendererDef d = sc_renderer_default_def();
  d.width = kW;
  d.height = kH;
  d.ground_shader = shader;
  d.fxaa = fxaa;
  scError err = {{0}};
  scRenderer *r = sc_renderer_create(&d, &err);
  if (!r)
    fprintf(stderr, "%s\n", err.message);
  return r;
}

// The toy car, one of its boxes translucent (the blended pass over the
// ground), three force arrows, on a slope or flat, followed from `elev_deg`.
static Fixture g_car;
static scRenderScene scene(double slope_rad, double elev_deg) {
  fixture_car(&g_car, 1.7, 0.3);
  g_car.visual[1].rgba[3] = 0.5;
  static scRenderArrow arrows[3] = {{{1.5, 0.3, 0.5}, {0, 0, 800}},
                                    {{1.5, -0.3, 0.5}, {0, 90, 700}},
                                    {{0.2, 0.0, 0.6}, {200, 0, 600}}};
  scRenderScene s = sc_render_scene_default(&g_car.model, g_car.pose);
  s.camera.mode = SC_CAMERA_FOLLOW;
  s.camera.link = 0;
  s.camera.distance_m = 8.0;
  s.camera.elevation_deg = elev_deg;
  s.ground.slope_rad = slope_rad;
  s.ground.height_m = slope_rad != 0.0 ? -0.02 : 0.0;
  s.overlay.arrow = arrows;
  s.overlay.narrow = 3;
  s.overlay.arrow_m_per_n = 1e-3;
  return s;
}

typedef struct Diff {
  double mean;     // mean |difference| over every channel [levels]
  double over8;    // fraction of pixels with a channel more than 8 apart
} Diff;

static Diff diff(const unsigned char *a, const unsigned char *b) {
  Diff d = {0.0, 0.0};
  long n = (long)kW * kH, over = 0;
  double sum = 0.0;
  for (long i = 0; i < n; ++i) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      int e = abs(a[3 * i + k] - b[3 * i + k]);
      sum += e;
      worst = e > worst ? e : worst;
    }
    over += worst > 8;
  }
  d.mean = sum / (3.0 * n);
  d.over8 = (double)over / n;
  return d;
}

// The two grounds draw the same picture. Where they may differ: each blend
// layer is stored in 8 bits premultiplied here and blended by llvmpipe
// there (under a level a layer), and the lines' anti-aliasing takes the
// cell's rate per pixel analytically here and as llvmpipe's differences
// over 2 x 2 pixels there, which moves a line's soft edge by a fraction
// of a pixel: only pixels on the lines' edges, and where the ground meets
// the model, can differ by more than a few levels. Bounds: a mean under
// 0.25 level (measured 0.02 on the car; a grid shifted by half a line
// width, or the checker's phase wrong, is several levels on average), and
// under 0.1 % of the pixels more than 8 levels apart (measured under
// 0.015 %; the grid's lines alone cover about 4 % of the image, so a
// misplaced grid fails). Compared without FXAA: over the CPU's ground it
// smooths only where OpenGL drew (the ground's lines are anti-aliased
// already), over the shader's everywhere (test_fxaa_kernels_agree checks
// the mask).
static void test_cpu_ground_is_the_shader_ground(void) {
  scRenderer *cpu = make(false, false), *ref = make(true, false);
  ENSURE(cpu && ref);
  const double slopes[2] = {0.0, 0.15}, elevs[2] = {20.0, 35.0};
  for (int k = 0; k < 2; ++k) {
    scRenderScene s = scene(slopes[k], elevs[k]);
    scError err = {{0}};
    ENSURE(sc_render_frame(cpu, &s, &err));
    ENSURE(sc_render_frame(ref, &s, &err));
    Diff d = diff(sc_renderer_pixels(cpu), sc_renderer_pixels(ref));
    printf("  slope %.2f rad, elevation %.0f deg: mean %.4f levels, %.4f %% "
           "of pixels > 8 levels\n",
           slopes[k], elevs[k], d.mean, 100.0 * d.over8);
    ENSURE(d.mean < 0.25);
    ENSURE(d.over8 < 1e-3);
  }
  sc_renderer_free(cpu);
  sc_renderer_free(ref);
}

// A camera below the ground sees it from beneath, over the model: the
// shader draws that (the CPU path is for an eye above); the bytes are the
// reference's.
static void test_below_the_ground_is_the_shader(void) {
  scRenderer *cpu = make(false, true), *ref = make(true, true);
  ENSURE(cpu && ref);
  scRenderScene s = scene(0.0, -10.0);
  scError err = {{0}};
  ENSURE(sc_render_frame(cpu, &s, &err));
  ENSURE(sc_render_frame(ref, &s, &err));
  ENSURE(memcmp(sc_renderer_pixels(cpu), sc_renderer_pixels(ref),
                (size_t)kW * kH * 3) == 0);
  sc_renderer_free(cpu);
  sc_renderer_free(ref);
}

// Every kernel this CPU has gives the baseline's bytes (the same IEEE
// operations in each), on a drawing with every kind of alpha, composited
// into the drawing and into an RGB image (top row first) with its luma;
// on a slope and on flat ground (where the rows near a level camera take
// the kernel's short way: ground.c's SC_GROUND_NEAR).
static void test_kernels_agree_on(double slope_rad) {
  const int rw = 333, rh = 201; // odd: the vector loops' remainders run
  size_t n = (size_t)rw * rh * 4;
  unsigned char *base = malloc(n), *other = malloc(n), *in = malloc(n),
                *rgb = malloc((size_t)rw * rh * 3),
                *luma = malloc((size_t)rw * rh), *drawn = malloc((size_t)rw * rh);
  ENSURE(base && other && in && rgb && luma && drawn);
  uint32_t seed = 7u;
  for (size_t i = 0; i < n; i += 4) {
    seed = seed * 1664525u + 1013904223u;
    unsigned a = (seed >> 24) % 4 == 0 ? 255u : (seed >> 24) % 4 == 1 ? 0u
                                                : (seed >> 8) & 0xffu;
    for (int k = 0; k < 3; ++k)
      in[i + k] = (unsigned char)(((seed >> (4 * k)) & 0xffu) * a / 255u);
    in[i + 3] = (unsigned char)a;
  }
  scRenderView v;
  memset(&v, 0, sizeof v);
  const double eye[3] = {-4.0, 7.0, 3.2}, target[3] = {1.3, 0.4, 0.4};
  memcpy(v.eye, eye, sizeof eye);
  memcpy(v.target, target, sizeof target);
  v.up[2] = 1.0;
  v.fov_deg = 40.0;
  v.near_m = 0.05;
  v.far_m = 150.0;
  v.width = rw;
  v.height = rh;
  scRenderGround g;
  memset(&g, 0, sizeof g);
  g.show = true;
  g.slope_rad = slope_rad;
  scGroundLook look = {{0.66f, 0.66f, 0.645f}, {0.6f, 0.6f, 0.585f},
                       {0.44f, 0.44f, 0.44f},  {0.8f, 0.84f, 0.88f},
                       0.018f, 1.0, 12.0, 100.0};
  memcpy(base, in, n);
  ENSURE(sc_render_ground_under(base, rw, NULL, NULL, (size_t)rw * 3, NULL,
                                NULL, rw, rh, &g, &v, &look, SC_ISA_SSE2));
  const char *names[] = {"sse2", "avx2", "avx512"};
  for (int isa = SC_ISA_SSE2; isa <= SC_ISA_AVX512; ++isa) {
    if (!sc_render_isa_has(isa)) {
      printf("  %s: not on this CPU\n", names[isa]);
      continue;
    }
    memcpy(other, in, n);
    ENSURE(sc_render_ground_under(other, rw, NULL, NULL, (size_t)rw * 3, NULL,
                                  NULL, rw, rh, &g, &v, &look, isa));
    ENSURE(memcmp(base, other, n) == 0);
    // ... and into an RGB image, top row first, the same colours
    memcpy(other, in, n);
    memset(drawn, 7, (size_t)rw * rh);
    ENSURE(sc_render_ground_under(other, rw, NULL, rgb, (size_t)rw * 3, luma,
                                  drawn, rw, rh, &g, &v, &look, isa));
    bool same = true;
    for (int y = 0; y < rh; ++y)
      for (int x = 0; x < rw; ++x) {
        const unsigned char *b = base + ((size_t)(rh - 1 - y) * rw + x) * 4;
        for (int k = 0; k < 3; ++k)
          same = same && rgb[((size_t)y * rw + x) * 3 + k] == b[k];
        // ... with fxaa.c's luma
        same = same && luma[(size_t)y * rw + x] ==
                           (unsigned char)((77u * b[0] + 150u * b[1] +
                                            29u * b[2]) >> 8);
        // ... and the drawing's key for fxaa: (alpha + luma + 1) / 2
        const unsigned char *d = in + ((size_t)(rh - 1 - y) * rw + x) * 4;
        unsigned dl = (77u * d[0] + 150u * d[1] + 29u * d[2]) >> 8;
        same = same && drawn[(size_t)y * rw + x] == (d[3] + dl + 1u) / 2u;
      }
    ENSURE(same);
    // ... and with only a part of it drawn (the renderer's framebuffer
    // covering where its drawing lies): the same image as a whole drawing
    // transparent outside that part, whatever bytes lie outside it
    const int part[4] = {37, 21, 290, 170}; // x0, y0, x1, y1 (bottom up)
    unsigned char *clear = malloc(n), *rgb2 = malloc((size_t)rw * rh * 3);
    ENSURE(clear && rgb2);
    memcpy(clear, in, n);
    memcpy(other, in, n);
    for (int y = 0; y < rh; ++y)
      for (int x = 0; x < rw; ++x)
        if (x < part[0] || x >= part[2] || y < part[1] || y >= part[3]) {
          memset(clear + ((size_t)y * rw + x) * 4, 0, 4);
          memset(other + ((size_t)y * rw + x) * 4, 0x5a + x % 7, 4);
        }
    ENSURE(sc_render_ground_under(clear, rw, NULL, rgb, (size_t)rw * 3, luma,
                                  drawn, rw, rh, &g, &v, &look, isa));
    unsigned char *luma2 = malloc((size_t)rw * rh),
                  *drawn2 = malloc((size_t)rw * rh);
    ENSURE(luma2 && drawn2);
    ENSURE(sc_render_ground_under(other + ((size_t)part[1] * rw + part[0]) * 4,
                                  rw, part, rgb2, (size_t)rw * 3, luma2, drawn2,
                                  rw, rh, &g, &v, &look, isa));
    ENSURE(memcmp(rgb, rgb2, (size_t)rw * rh * 3) == 0);
    ENSURE(memcmp(luma, luma2, (size_t)rw * rh) == 0);
    ENSURE(memcmp(drawn, drawn2, (size_t)rw * rh) == 0);
    // a part outside the image, or into the drawing with a part: refused
    const int out_of[4] = {0, 0, rw + 1, rh};
    ENSURE(!sc_render_ground_under(other, rw, out_of, rgb2, (size_t)rw * 3,
                                   luma2, drawn2, rw, rh, &g, &v, &look, isa));
    ENSURE(!sc_render_ground_under(other, rw, part, NULL, (size_t)rw * 3, NULL,
                                   NULL, rw, rh, &g, &v, &look, isa));
    free(clear);
    free(rgb2);
    free(luma2);
    free(drawn2);
    printf("  %s: the baseline's bytes, also drawn in part\n", names[isa]);
  }
  free(base);
  free(other);
  free(in);
  free(rgb);
  free(luma);
  free(drawn);
}

static void test_kernels_agree(void) {
  test_kernels_agree_on(0.05);
  test_kernels_agree_on(0.0);
}

// fxaa.c's kernels (built for each instruction set) give the baseline's
// bytes on a frame of the car drawn without anti-aliasing, and the same
// with the luma given (as the ground's kernel makes it) as when fxaa
// computes it.
static void test_fxaa_kernels_agree(void) {
  scRendererDef d = sc_renderer_default_def();
  d.width = kW;
  d.height = kH;
  d.fxaa = false;
  scError err = {{0}};
  scRenderer *r = sc_renderer_create(&d, &err);
  ENSURE(r);
  scRenderScene s = scene(0.0, 20.0);
  ENSURE(sc_render_frame(r, &s, &err));
  size_t n = (size_t)kW * kH * 3;
  const unsigned char *in = sc_renderer_pixels(r);
  unsigned char *base = malloc(n), *other = malloc(n),
                *luma = malloc((size_t)kW * kH);
  ENSURE(base && other && luma);
  ENSURE(sc_render_fxaa_isa(in, base, luma, false, NULL, kW, kH, kRow, 0, 0, kW,
                            kH, SC_ISA_SSE2));
  ENSURE(memcmp(base, in, n) != 0); // it smoothed something
  // With OpenGL's layer given: its key is the image's own luma in a
  // diagonal band (edges of both directions cross its border) and flat
  // elsewhere; a pixel is smoothed only where the key's range over its
  // cross reaches 8 (fxaa.c's kLayerEdge).
  unsigned char *drawn = malloc((size_t)kW * kH),
                *all = malloc((size_t)kW * kH), *masked = malloc(n),
                *with_all = malloc(n), *inplace = malloc(n);
  ENSURE(drawn && all && masked && with_all && inplace);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      size_t i = (size_t)y * kW + x;
      unsigned l =
          (77u * in[3 * i] + 150u * in[3 * i + 1] + 29u * in[3 * i + 2]) >> 8;
      all[i] = (unsigned char)l;
      drawn[i] = (unsigned char)((x + 2 * y) % 200 < 100 ? l : 40);
    }
  ENSURE(sc_render_fxaa_isa(in, masked, luma, false, drawn, kW, kH, kRow, 0, 0,
                            kW, kH, SC_ISA_SSE2));
  ENSURE(sc_render_fxaa_isa(in, with_all, luma, false, all, kW, kH, kRow, 0, 0,
                            kW, kH, SC_ISA_SSE2));
  // every edge of the image an edge of the layer: as no layer
  ENSURE(memcmp(with_all, base, n) == 0);
  long kept = 0, smoothed = 0;
  for (int y = 1; y < kH - 1; ++y)
    for (int x = 1; x < kW - 1; ++x) {
      size_t i = (size_t)y * kW + x;
      const unsigned char c[5] = {drawn[i], drawn[i - 1], drawn[i + 1],
                                  drawn[i - kW], drawn[i + kW]};
      int lo = 255, hi = 0;
      for (int k = 0; k < 5; ++k) {
        lo = c[k] < lo ? c[k] : lo;
        hi = c[k] > hi ? c[k] : hi;
      }
      bool edge = hi - lo >= 8;
      bool changed = memcmp(masked + 3 * i, in + 3 * i, 3) != 0;
      // no edge of the layer in its cross: as drawn; else as with none
      ENSURE(edge || !changed);
      if (edge)
        ENSURE(memcmp(masked + 3 * i, base + 3 * i, 3) == 0);
      kept += !edge && memcmp(base + 3 * i, in + 3 * i, 3) != 0;
      smoothed += changed;
    }
  ENSURE(kept > 0 && smoothed > 0); // the layer decided some pixels
  const char *names[] = {"sse2", "avx2", "avx512"};
  for (int isa = SC_ISA_SSE2; isa <= SC_ISA_AVX512; ++isa) {
    if (!sc_render_isa_has(isa)) {
      printf("  fxaa %s: not on this CPU\n", names[isa]);
      continue;
    }
    ENSURE(sc_render_fxaa_isa(in, other, luma, false, NULL, kW, kH, kRow, 0, 0,
                              kW, kH, isa));
    ENSURE(memcmp(base, other, n) == 0);
    ENSURE(sc_render_fxaa_isa(in, other, luma, false, drawn, kW, kH, kRow, 0, 0,
                              kW, kH, isa));
    ENSURE(memcmp(masked, other, n) == 0);
    // in place: the same bytes as into another image
    memcpy(inplace, in, n);
    ENSURE(sc_render_fxaa_isa(inplace, inplace, luma, false, NULL, kW, kH, kRow,
                              0, 0, kW, kH, isa));
    ENSURE(memcmp(base, inplace, n) == 0);
    memcpy(inplace, in, n);
    ENSURE(sc_render_fxaa_isa(inplace, inplace, luma, false, drawn, kW, kH,
                              kRow, 0, 0, kW, kH, isa));
    ENSURE(memcmp(masked, inplace, n) == 0);
    for (size_t i = 0; i < (size_t)kW * kH; ++i)
      luma[i] = (unsigned char)((77u * in[3 * i] + 150u * in[3 * i + 1] +
                                 29u * in[3 * i + 2]) >>
                                8);
    memset(other, 0, n);
    ENSURE(sc_render_fxaa_isa(in, other, luma, true, NULL, kW, kH, kRow, 0, 0,
                              kW, kH, isa));
    ENSURE(memcmp(base, other, n) == 0);
    printf("  fxaa %s: the baseline's bytes\n", names[isa]);
  }
  free(base);
  free(other);
  free(luma);
  free(drawn);
  free(all);
  free(masked);
  free(with_all);
  free(inplace);
  sc_renderer_free(r);
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_cpu_ground_is_the_shader_ground, filter);
  RUN_TEST(test_below_the_ground_is_the_shader, filter);
  RUN_TEST(test_kernels_agree, filter);
  RUN_TEST(test_fxaa_kernels_agree, filter);
  TEST_MAIN_END();
}
