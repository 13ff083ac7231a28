// Benchmark: the renderer at 1280 x 720 on a 40-primitive scene (the toy
// car of tests/render/fixtures.h driving over the grid, its wheels turning,
// a follow camera): milliseconds per frame to render (by anti-aliasing),
// to encode a PNG (by libpng settings), and the wall time per frame of a
// frame loop that also writes PNGs through the frame writer (its worker
// thread), against the same loop rendering only. Ratios are the figure of
// merit; the absolute milliseconds depend on the machine.
//
// Usage: render_bench [frames [repeats [example.png]]]
//   frames   frames per measurement (default 60)
//   repeats  measurements per case, the minimum reported (default 5)
//   example  also write the frame that is encoded there (docs/img/)
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fixtures.h"
#include "sidcar/render.h"

enum { kW = 1280, kH = 720 };

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static long parse_count(const char *s, const char *what) {
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || *end || errno || v < 1) {
    fprintf(stderr, "render_bench: %s must be a whole number >= 1\n", what);
    exit(2);
  }
  return v;
}

// The scene of frame i: the car 5 cm further each frame, wheels turning,
// the camera following the chassis from a fixed distance (as in a run).
static Fixture g_car;
static scRenderScene scene_at(long i, bool model) {
  fixture_car(&g_car, 0.05 * (double)i, 0.16 * (double)i);
  scRenderScene s =
      sc_render_scene_default(model ? &g_car.model : NULL, g_car.pose);
  s.camera.mode = SC_CAMERA_FOLLOW;
  s.camera.link = 0;
  s.camera.distance_m = 8.5;
  s.camera.target[2] = 0.2;
  if (!model) {
    // The same view without the model to follow: ground alone.
    double az = s.camera.azimuth_deg * M_PI / 180.0,
           el = s.camera.elevation_deg * M_PI / 180.0;
    s.camera.mode = SC_CAMERA_FIXED;
    s.camera.target[0] = g_car.pose[0].p[0];
    s.camera.target[2] = g_car.pose[0].p[2] + 0.2;
    s.camera.eye[0] = s.camera.target[0] + 8.5 * cos(el) * cos(az);
    s.camera.eye[1] = 8.5 * cos(el) * sin(az);
    s.camera.eye[2] = s.camera.target[2] + 8.5 * sin(el);
  }
  s.overlay.has_time = true;
  s.overlay.time_s = (double)i / 30.0;
  s.overlay.title = "toy_car";
  s.overlay.has_engine_speed = true;
  s.overlay.engine_speed_rad_s = 90.0;
  s.overlay.has_vehicle_speed = true;
  s.overlay.vehicle_speed_m_s = 1.5;
  return s;
}

typedef struct RenderCase {
  const char *name;
  int supersample;
  bool fxaa, shadow, model;
  double best; // ms per frame
} RenderCase;

static scRenderer *make(int ss, bool fxaa) {
  scRendererDef d = sc_renderer_default_def();
  d.supersample = ss;
  d.fxaa = fxaa;
  scError err = {{0}};
  scRenderer *r = sc_renderer_create(&d, &err);
  if (!r) {
    fprintf(stderr, "render_bench: %s\n", err.message);
    exit(1);
  }
  return r;
}

static double time_render(RenderCase *c, long frames) {
  scRenderer *r = make(c->supersample, c->fxaa);
  scRenderScene s = scene_at(0, c->model);
  sc_render_frame(r, &s, NULL); // warm-up: shaders are compiled here
  double t0 = now_ms();
  for (long i = 0; i < frames; ++i) {
    s = scene_at(i, c->model);
    s.ground.shadow = c->shadow;
    scError err = {{0}};
    if (!sc_render_frame(r, &s, &err)) {
      fprintf(stderr, "render_bench: %s\n", err.message);
      exit(1);
    }
  }
  double ms = (now_ms() - t0) / (double)frames;
  sc_renderer_free(r);
  return ms;
}

typedef struct PngCase {
  const char *name;
  scPngSettings st;
  double best; // ms per frame
  size_t bytes;
} PngCase;

// The writer loop: render each frame, push it; the worker encodes. With
// dir NULL, render only (the baseline); with `inline_png`, encode on this
// thread instead of the worker.
static double time_loop(const char *dir, bool inline_png, long frames) {
  scRenderer *r = make(1, true);
  scFrameWriter *w = NULL;
  if (dir && !inline_png) {
    scFrameWriterDef d = sc_frame_writer_default_def(kW, kH);
    d.frames_dir = dir;
    scError err = {{0}};
    w = sc_frame_writer_create(&d, &err);
    if (!w) {
      fprintf(stderr, "render_bench: %s\n", err.message);
      exit(1);
    }
  }
  scRenderScene s = scene_at(0, true);
  sc_render_frame(r, &s, NULL);
  scPngSettings st = sc_png_default_settings();
  double t0 = now_ms();
  for (long i = 0; i < frames; ++i) {
    s = scene_at(i, true);
    if (!sc_render_frame(r, &s, NULL))
      exit(1);
    if (w && !sc_frame_writer_push(w, sc_renderer_pixels(r), NULL))
      exit(1);
    if (dir && inline_png) {
      char path[512];
      snprintf(path, sizeof path, "%s/frame_%06ld.png", dir, i);
      if (!sc_png_write(path, sc_renderer_pixels(r), kW, kH, kW * 3, &st, NULL))
        exit(1);
    }
  }
  if (w && !sc_frame_writer_close(w, NULL))
    exit(1); // all written
  double ms = (now_ms() - t0) / (double)frames;
  sc_renderer_free(r);
  if (dir)
    for (long i = 0; i < frames; ++i) {
      char path[512];
      snprintf(path, sizeof path, "%s/frame_%06ld.png", dir, i);
      unlink(path);
    }
  return ms;
}

int main(int argc, char **argv) {
  long frames = argc > 1 ? parse_count(argv[1], "frames") : 60;
  long repeats = argc > 2 ? parse_count(argv[2], "repeats") : 5;
  unsetenv("DISPLAY");

  RenderCase rc[] = {
      {"ground only, no model (floor)", 1, false, true, false, 1e30},
      {"no anti-aliasing", 1, false, true, true, 1e30},
      {"fxaa (default)", 1, true, true, true, 1e30},
      {"fxaa, no shadow", 1, true, false, true, 1e30},
      {"supersample 2x", 2, false, true, true, 1e30},
      {"supersample 3x (sidcar render still)", 3, false, true, true, 1e30},
  };
  enum { nrc = sizeof rc / sizeof rc[0] };
  PngCase pc[] = {
      {"libpng default: level 6, adaptive",
       {6, SC_PNG_FILTER_ADAPTIVE, SC_PNG_LIBPNG},
       1e30,
       0},
      {"libpng level 1, adaptive", {1, SC_PNG_FILTER_ADAPTIVE, SC_PNG_LIBPNG},
       1e30, 0},
      {"libpng level 1, none", {1, SC_PNG_FILTER_NONE, SC_PNG_LIBPNG}, 1e30,
       0},
      {"libpng level 1, sub", {1, SC_PNG_FILTER_SUB, SC_PNG_LIBPNG}, 1e30, 0},
      {"libpng level 1, up", {1, SC_PNG_FILTER_UP, SC_PNG_LIBPNG}, 1e30, 0},
      {"libpng level 6, none", {6, SC_PNG_FILTER_NONE, SC_PNG_LIBPNG}, 1e30,
       0},
      {"libdeflate level 1, none",
       {1, SC_PNG_FILTER_NONE, SC_PNG_LIBDEFLATE},
       1e30,
       0},
      {"libdeflate level 1, sub", {1, SC_PNG_FILTER_SUB, SC_PNG_LIBDEFLATE},
       1e30, 0},
      {"libdeflate level 2, none", {2, SC_PNG_FILTER_NONE, SC_PNG_LIBDEFLATE},
       1e30, 0},
      {"libdeflate level 6, none", {6, SC_PNG_FILTER_NONE, SC_PNG_LIBDEFLATE},
       1e30, 0},
      {"ISA-L level 0, none", {0, SC_PNG_FILTER_NONE, SC_PNG_ISAL}, 1e30, 0},
      {"ISA-L level 1, none (chosen)", {1, SC_PNG_FILTER_NONE, SC_PNG_ISAL},
       1e30, 0},
      {"ISA-L level 1, sub", {1, SC_PNG_FILTER_SUB, SC_PNG_ISAL}, 1e30, 0},
      {"ISA-L level 2, none", {2, SC_PNG_FILTER_NONE, SC_PNG_ISAL}, 1e30, 0},
      {"ISA-L level 3, none", {3, SC_PNG_FILTER_NONE, SC_PNG_ISAL}, 1e30, 0},
  };
  enum { npc = sizeof pc / sizeof pc[0] };

  // One rendered frame to encode.
  scRenderer *r = make(1, true);
  scRenderScene s = scene_at(20, true);
  // Forces at the engine mounts, as a run would show them [N].
  scRenderArrow mounts[3] = {{{2.3, 0.34, 0.41}, {0, 0, 420}},
                             {{2.3, -0.34, 0.41}, {0, 40, 380}},
                             {{2.0, 0, 0.26}, {-150, 0, 260}}};
  s.overlay.arrow = mounts;
  s.overlay.narrow = 3;
  if (!sc_render_frame(r, &s, NULL))
    return 1;
  unsigned char *img = malloc((size_t)kW * kH * 3);
  if (!img)
    return 1;
  memcpy(img, sc_renderer_pixels(r), (size_t)kW * kH * 3);
  sc_renderer_free(r);
  if (argc > 3) {
    scPngSettings st = sc_png_default_settings();
    scError err = {{0}};
    if (!sc_png_write(argv[3], img, kW, kH, kW * 3, &st, &err)) {
      fprintf(stderr, "render_bench: %s\n", err.message);
      return 1;
    }
  }

  char dir[] = "/tmp/sidcar-render-bench-XXXXXX";
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  double loop_render = 1e30, loop_writer = 1e30, loop_inline = 1e30;
  // Round robin over all cases, so that drifts in machine load hit each.
  for (long rep = 0; rep < repeats; ++rep) {
    for (int i = 0; i < nrc; ++i) {
      double ms = time_render(&rc[i], frames);
      if (ms < rc[i].best)
        rc[i].best = ms;
    }
    for (int i = 0; i < npc; ++i) {
      long n = frames < 20 ? frames : 20;
      double t0 = now_ms();
      for (long k = 0; k < n; ++k) {
        unsigned char *png = NULL;
        size_t len = 0;
        if (!sc_png_encode(img, kW, kH, kW * 3, &pc[i].st, &png, &len, NULL))
          return 1;
        pc[i].bytes = len;
        free(png);
      }
      double ms = (now_ms() - t0) / (double)n;
      if (ms < pc[i].best)
        pc[i].best = ms;
    }
    double a = time_loop(NULL, false, frames);
    double b = time_loop(dir, false, frames);
    double c = time_loop(dir, true, frames);
    if (a < loop_render)
      loop_render = a;
    if (b < loop_writer)
      loop_writer = b;
    if (c < loop_inline)
      loop_inline = c;
  }
  rmdir(dir);

  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const char *lp = getenv("LP_NUM_THREADS");
  printf("render_bench: %d x %d, 40 primitives, %ld frames x best of %ld, "
         "%ld cores, LP_NUM_THREADS %s (the renderer's unless given)\n\n",
         kW, kH, frames, repeats, cores, lp ? lp : "unset");
  double base = rc[2].best;
  printf("%-40s %10s %10s\n", "render (sc_render_frame)", "ms/frame", "ratio");
  for (int i = 0; i < nrc; ++i)
    printf("%-40s %10.2f %10.2f\n", rc[i].name, rc[i].best, rc[i].best / base);
  printf("\n%-40s %10s %10s %10s\n", "encode (sc_png_encode)", "ms/frame",
         "ratio", "KiB");
  for (int i = 0; i < npc; ++i)
    printf("%-40s %10.2f %10.2f %10.0f\n", pc[i].name, pc[i].best,
           pc[i].best / pc[0].best, pc[i].bytes / 1024.0);
  printf("\n%-40s %10s %10s\n", "frame loop (render + write), wall", "ms/frame",
         "ratio");
  printf("%-40s %10.2f %10.2f\n", "render only (baseline)", loop_render, 1.0);
  printf("%-40s %10.2f %10.2f\n", "render + PNG on the writer's worker",
         loop_writer, loop_writer / loop_render);
  printf("%-40s %10.2f %10.2f\n", "render + PNG on the same thread",
         loop_inline, loop_inline / loop_render);
  free(img);
  return 0;
}
