// PNG encoding and the frame writer: every setting decodes to the pixels
// given; frames land as DIR/frame_NNNNNN.png in push order, byte-identical
// across runs; the ffmpeg pipe gets the raw frames (a stand-in ffmpeg
// script records them), and a missing ffmpeg gives a clear message.
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render_internal.h"
#include "sidcar/render.h"
#include "test.h"

static char g_dir[64];
enum { kW = 97, kH = 61 }; // odd sizes: rows are not 4-byte aligned

// A frame with a gradient, a frame-dependent square, and noise (so that
// the filters and compression have something to do).
static void make_frame_rows(unsigned char *rgb, size_t stride, int frame) {
  unsigned s = 12345u + (unsigned)frame * 7919u;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      unsigned char *p = rgb + (size_t)y * stride + (size_t)x * 3;
      s = s * 1103515245u + 12345u;
      bool in = x >= 10 + frame * 5 && x < 30 + frame * 5 && y >= 20 && y < 40;
      p[0] = (unsigned char)(in ? 250 : x * 2);
      p[1] = (unsigned char)(y * 4);
      p[2] = (unsigned char)((s >> 16) & 0x3f);
    }
}

static void make_frame(unsigned char *rgb, int frame) {
  make_frame_rows(rgb, (size_t)kW * 3, frame);
}

static unsigned char *read_file(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  unsigned char *d = malloc(n > 0 ? (size_t)n : 1);
  if (d && fread(d, 1, (size_t)n, fp) != (size_t)n) {
    free(d);
    d = NULL;
  }
  fclose(fp);
  *len = (size_t)n;
  return d;
}

// Decodes a PNG (memory) to RGB with libpng's simplified API.
static bool decode(const unsigned char *png, size_t len, unsigned char *rgb,
                   int w, int h) {
  png_image im;
  memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&im, png, len))
    return false;
  im.format = PNG_FORMAT_RGB;
  bool ok = (int)im.width == w && (int)im.height == h &&
            png_image_finish_read(&im, NULL, rgb, 0, NULL);
  png_image_free(&im);
  return ok;
}

static void test_png_settings_round_trip(void) {
  unsigned char rgb[kW * kH * 3], back[kW * kH * 3];
  make_frame(rgb, 0);
  // The three compressors, every level step (ISA-L: each of its 0..3) and
  // filter (libdeflate's and ISA-L's PNG chunks are written by
  // png_write.c: libpng decoding them, CRCs checked, is the test of their
  // layout).
  for (int d = SC_PNG_LIBPNG; d <= SC_PNG_ISAL; ++d)
    for (int level = 0; level <= (d == SC_PNG_ISAL ? 3 : 9);
         level += d == SC_PNG_ISAL ? 1 : 3)
      for (int f = SC_PNG_FILTER_NONE; f <= SC_PNG_FILTER_ADAPTIVE; ++f) {
        scPngSettings st = {level, (scPngFilter)f, (scPngDeflater)d};
        unsigned char *png = NULL;
        size_t len = 0;
        scError err = {{0}};
        bool encoded = sc_png_encode(rgb, kW, kH, kW * 3, &st, &png, &len, &err);
        if (d != SC_PNG_LIBPNG && f == SC_PNG_FILTER_ADAPTIVE) {
          // adaptive filtering is libpng's: refused with a message
          ENSURE(!encoded);
          ENSURE(strstr(err.message, "adaptive") != NULL);
          continue;
        }
        ENSURE(encoded);
        memset(back, 0, sizeof back);
        bool ok = decode(png, len, back, kW, kH);
        free(png);
        ENSURE(ok);
        ENSURE(memcmp(rgb, back, sizeof rgb) == 0);
      }
  scPngSettings bad = {10, SC_PNG_FILTER_NONE, SC_PNG_LIBDEFLATE};
  unsigned char *png = NULL;
  size_t len = 0;
  scError err = {{0}};
  ENSURE(!sc_png_encode(rgb, kW, kH, kW * 3, &bad, &png, &len, &err));
  ENSURE(strstr(err.message, "level") != NULL);
  scPngSettings bad_isal = {4, SC_PNG_FILTER_NONE, SC_PNG_ISAL};
  ENSURE(!sc_png_encode(rgb, kW, kH, kW * 3, &bad_isal, &png, &len, &err));
  ENSURE(strstr(err.message, "level 4 must be 0..3") != NULL);
  scPngSettings bad_deflater = {1, SC_PNG_FILTER_NONE, (scPngDeflater)3};
  ENSURE(!sc_png_encode(rgb, kW, kH, kW * 3, &bad_deflater, &png, &len, &err));
  ENSURE(strstr(err.message, "deflater 3") != NULL);
}

// Incompressible pixels (white noise) need stored blocks: the output bound
// must hold them; and a compressor's state kept between images (the
// frame writer's scratch) must not leak from one image into the next: the
// same image encoded after another gives the same bytes as the first time.
static void test_png_noise_and_scratch_reuse(void) {
  enum { kNW = 301, kNH = 203 }; // > 64 KiB of noise: several stored blocks
  static unsigned char noise[kNW * kNH * 3], back[kNW * kNH * 3];
  unsigned s = 2463534242u;
  for (size_t i = 0; i < sizeof noise; ++i) {
    s ^= s << 13, s ^= s >> 17, s ^= s << 5; // xorshift32
    noise[i] = (unsigned char)(s >> 24);
  }
  unsigned char frame[kW * kH * 3];
  make_frame(frame, 2);
  for (int d = SC_PNG_LIBDEFLATE; d <= SC_PNG_ISAL; ++d)
    for (int level = 0; level <= 3; ++level) {
      scPngSettings st = {level, SC_PNG_FILTER_NONE, (scPngDeflater)d};
      scPngScratch scratch = {0};
      char path[128];
      snprintf(path, sizeof path, "%s/noise.png", g_dir);
      scError err = {{0}};
      ENSURE(sc_png_write_with(path, noise, kNW, kNH, kNW * 3, false, &st,
                               &scratch,
                               &err));
      size_t len = 0;
      unsigned char *png = read_file(path, &len);
      ENSURE(png != NULL && decode(png, len, back, kNW, kNH));
      ENSURE(memcmp(noise, back, sizeof noise) == 0);
      // the frame, then the noise again, then the frame: same bytes
      snprintf(path, sizeof path, "%s/frame_a.png", g_dir);
      ENSURE(sc_png_write_with(path, frame, kW, kH, kW * 3, false, &st,
                               &scratch,
                               &err));
      ENSURE(sc_png_write_with(path, noise, kNW, kNH, kNW * 3, false, &st,
                               &scratch,
                               &err));
      size_t len2 = 0;
      unsigned char *png2 = read_file(path, &len2);
      ENSURE(png2 != NULL && len2 == len && memcmp(png, png2, len) == 0);
      // the frame given in the PNG's own rows (the frame writer's slots,
      // compressed where they lie): the same file as from packed rows
      size_t prow = (size_t)kW * 3 + 1;
      unsigned char *rows = calloc(kH, prow);
      ENSURE(rows != NULL);
      for (int y = 0; y < kH; ++y)
        memcpy(rows + y * prow + 1, frame + (size_t)y * kW * 3, kW * 3);
      char path_b[160];
      snprintf(path_b, sizeof path_b, "%s/frame_b.png", g_dir);
      ENSURE(sc_png_write_with(path, frame, kW, kH, kW * 3, false, &st,
                               &scratch, &err));
      ENSURE(sc_png_write_with(path_b, rows + 1, kW, kH, prow, true, &st,
                               &scratch, &err));
      size_t la = 0, lb = 0;
      unsigned char *pa = read_file(path, &la), *pb = read_file(path_b, &lb);
      ENSURE(pa && pb && la == lb && memcmp(pa, pb, la) == 0);
      free(pa);
      free(pb);
      free(rows);
      unlink(path_b);
      free(png);
      free(png2);
      sc_png_scratch_free(&scratch);
      unlink(path);
      snprintf(path, sizeof path, "%s/noise.png", g_dir);
      unlink(path);
    }
}

// sc_png_write: the file appears whole; a bad path leaves nothing.
static void test_png_write(void) {
  unsigned char rgb[kW * kH * 3], back[kW * kH * 3];
  make_frame(rgb, 1);
  char path[128];
  snprintf(path, sizeof path, "%s/one.png", g_dir);
  scPngSettings st = sc_png_default_settings();
  scError err = {{0}};
  ENSURE(sc_png_write(path, rgb, kW, kH, kW * 3, &st, &err));
  size_t len;
  unsigned char *d = read_file(path, &len);
  ENSURE(d != NULL);
  bool ok = decode(d, len, back, kW, kH);
  free(d);
  ENSURE(ok && memcmp(rgb, back, sizeof rgb) == 0);
  struct stat sb;
  ENSURE(stat(path, &sb) == 0 && (sb.st_mode & 0044) != 0); // umask 022
  unlink(path);
  snprintf(path, sizeof path, "%s/no/such/dir/x.png", g_dir);
  ENSURE(!sc_png_write(path, rgb, kW, kH, kW * 3, &st, &err));
  ENSURE(strstr(err.message, "x.png") != NULL);
}

// Frames 0..n-1 (make_frame), pushed; with in_slot, every other one made
// in the writer's slot instead (sc_frame_writer_slot, _queue).
static bool write_frames_by(const char *dir, int n, int first, bool in_slot,
                            scError *err) {
  scFrameWriterDef def = sc_frame_writer_default_def(kW, kH);
  def.frames_dir = dir;
  def.first_index = first;
  def.queue_frames = 2; // pushes wait for the worker
  scFrameWriter *w = sc_frame_writer_create(&def, err);
  if (!w)
    return false;
  unsigned char rgb[kW * kH * 3];
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) {
    if (in_slot && i % 2 == 0) {
      unsigned char *slot = sc_frame_writer_slot(w, err);
      ok = slot != NULL;
      if (ok) {
        make_frame_rows(slot, sc_frame_writer_stride(w), i);
        sc_frame_writer_queue(w);
      }
      continue;
    }
    make_frame(rgb, i);
    ok = sc_frame_writer_push(w, rgb, err);
  }
  ok = ok && sc_frame_writer_count(w) == n;
  return sc_frame_writer_close(w, err) && ok;
}

static bool write_frames(const char *dir, int n, int first, scError *err) {
  return write_frames_by(dir, n, first, false, err);
}

static void test_frames_in_order_and_identical(void) {
  char a[128], b[128];
  snprintf(a, sizeof a, "%s/run_a", g_dir);
  snprintf(b, sizeof b, "%s/run_b/", g_dir); // a trailing slash is fine
  scError err = {{0}};
  // (the second run fills every other frame in the writer's own slot)
  bool ok = write_frames(a, 7, 0, &err) && write_frames_by(b, 7, 0, true, &err);
  if (!ok)
    fprintf(stderr, "%s\n", err.message);
  ENSURE(ok);
  unsigned char want[kW * kH * 3], got[kW * kH * 3];
  for (int i = 0; i < 7; ++i) {
    char pa[160], pb[160];
    snprintf(pa, sizeof pa, "%s/frame_%06d.png", a, i);
    snprintf(pb, sizeof pb, "%s/run_b/frame_%06d.png", g_dir, i);
    size_t la, lb;
    unsigned char *da = read_file(pa, &la), *db = read_file(pb, &lb);
    bool same = da && db && la == lb && memcmp(da, db, la) == 0;
    make_frame(want, i);
    bool right = da && decode(da, la, got, kW, kH) &&
                 memcmp(want, got, sizeof want) == 0;
    free(da);
    free(db);
    ENSURE(same);  // byte-identical across runs
    ENSURE(right); // frame i holds the i-th push
    unlink(pa);
    unlink(pb);
  }
  char extra[160];
  snprintf(extra, sizeof extra, "%s/frame_000007.png", a);
  ENSURE(access(extra, F_OK) != 0);
  rmdir(a);
  snprintf(extra, sizeof extra, "%s/run_b", g_dir);
  rmdir(extra);
}

static void test_first_index_and_bad_dir(void) {
  char dir[128];
  snprintf(dir, sizeof dir, "%s/numbered", g_dir);
  scError err = {{0}};
  ENSURE(write_frames(dir, 2, 41, &err));
  char p[160];
  snprintf(p, sizeof p, "%s/frame_000041.png", dir);
  ENSURE(access(p, F_OK) == 0);
  unlink(p);
  snprintf(p, sizeof p, "%s/frame_000042.png", dir);
  ENSURE(access(p, F_OK) == 0);
  unlink(p);
  rmdir(dir);
  // A file where the directory should be.
  snprintf(p, sizeof p, "%s/plain_file", g_dir);
  FILE *fp = fopen(p, "w");
  ENSURE(fp != NULL);
  fclose(fp);
  ENSURE(!write_frames(p, 1, 0, &err));
  ENSURE(strstr(err.message, "not a directory") != NULL);
  unlink(p);
  scFrameWriterDef def = sc_frame_writer_default_def(kW, kH);
  ENSURE(!sc_frame_writer_create(&def, &err)); // neither dir nor video
  ENSURE(strstr(err.message, "neither") != NULL);
}

// A missing ffmpeg: the message says it is not installed and how to get
// it, by name on PATH or by path.
static void test_no_ffmpeg_message(void) {
  scFrameWriterDef def = sc_frame_writer_default_def(kW, kH);
  char video[128];
  snprintf(video, sizeof video, "%s/out.mp4", g_dir);
  def.video_path = video;
  def.ffmpeg = "sidcar-test-no-such-ffmpeg";
  scError err = {{0}};
  ENSURE(sc_frame_writer_create(&def, &err) == NULL);
  ENSURE(strstr(err.message, "not installed") != NULL);
  ENSURE(strstr(err.message, "apt-get install ffmpeg") != NULL);
  def.ffmpeg = "/nonexistent/bin/ffmpeg";
  ENSURE(sc_frame_writer_create(&def, &err) == NULL);
  ENSURE(strstr(err.message, "/nonexistent/bin/ffmpeg") != NULL);
  ENSURE(access(video, F_OK) != 0);
}

// A stand-in ffmpeg (a shell script) receives the frames raw on its
// standard input with the size and rate on its command line; one that
// fails is reported.
static void test_ffmpeg_pipe(void) {
  char script[128], video[128], args[128];
  snprintf(script, sizeof script, "%s/fake-ffmpeg", g_dir);
  snprintf(video, sizeof video, "%s/out.mp4", g_dir);
  snprintf(args, sizeof args, "%s/args.txt", g_dir);
  FILE *fp = fopen(script, "w");
  ENSURE(fp != NULL);
  // The last argument is the output file.
  fprintf(fp,
          "#!/bin/sh\necho \"$@\" > '%s'\n"
          "for last in \"$@\"; do :; done\ncat > \"$last\"\n",
          args);
  fclose(fp);
  chmod(script, 0755);
  scFrameWriterDef def = sc_frame_writer_default_def(kW, kH);
  def.video_path = video;
  def.ffmpeg = script;
  def.fps = 25.0;
  scError err = {{0}};
  scFrameWriter *w = sc_frame_writer_create(&def, &err);
  if (!w)
    fprintf(stderr, "%s\n", err.message);
  ENSURE(w != NULL);
  unsigned char rgb[kW * kH * 3];
  bool ok = true;
  for (int i = 0; i < 5; ++i) {
    make_frame(rgb, i);
    ok = ok && sc_frame_writer_push(w, rgb, &err);
  }
  ok = sc_frame_writer_close(w, &err) && ok;
  if (!ok)
    fprintf(stderr, "%s\n", err.message);
  ENSURE(ok);
  size_t len = 0, alen = 0;
  unsigned char *d = read_file(video, &len);
  unsigned char *a = read_file(args, &alen);
  ENSURE(d != NULL && a != NULL);
  make_frame(rgb, 4);
  bool last_frame = len == 5u * sizeof rgb &&
                    memcmp(d + 4 * sizeof rgb, rgb, sizeof rgb) == 0;
  a[alen ? alen - 1 : 0] = 0;
  bool has_size = strstr((char *)a, "-video_size 97x61") != NULL &&
                  strstr((char *)a, "-framerate 25") != NULL &&
                  strstr((char *)a, "rgb24") != NULL;
  free(d);
  free(a);
  ENSURE(last_frame);
  ENSURE(has_size);
  unlink(video);
  unlink(args);

  // An ffmpeg that exits at once with status 3.
  fp = fopen(script, "w");
  ENSURE(fp != NULL);
  fprintf(fp, "#!/bin/sh\nexit 3\n");
  fclose(fp);
  w = sc_frame_writer_create(&def, &err);
  ENSURE(w != NULL);
  ok = true;
  for (int i = 0; i < 50 && ok; ++i)
    ok = sc_frame_writer_push(w, rgb, &err);
  ok = sc_frame_writer_close(w, &err) && ok;
  ENSURE(!ok);
  ENSURE(strstr(err.message, "ffmpeg") != NULL);
  unlink(script);
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  umask(022);
  const char *filter = argc > 1 ? argv[1] : NULL;
  snprintf(g_dir, sizeof g_dir, "/tmp/sidcar-frames-XXXXXX");
  if (!mkdtemp(g_dir)) {
    perror("mkdtemp");
    return 1;
  }
  RUN_TEST(test_png_settings_round_trip, filter);
  RUN_TEST(test_png_noise_and_scratch_reuse, filter);
  RUN_TEST(test_png_write, filter);
  RUN_TEST(test_frames_in_order_and_identical, filter);
  RUN_TEST(test_first_index_and_bad_dir, filter);
  RUN_TEST(test_no_ffmpeg_message, filter);
  RUN_TEST(test_ffmpeg_pipe, filter);
  rmdir(g_dir);
  TEST_MAIN_END();
}
