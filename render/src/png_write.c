// PNG encoding through libpng, to memory or to a file that appears whole.
// The settings (zlib level, row filter) were chosen by measurement: see
// docs/render.md and bench/render_bench.c.
#include <errno.h>
#include <fcntl.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sidcar/output_file.h"

#include "render_internal.h"

scPngSettings sc_png_default_settings(void) {
  scPngSettings s = {1, SC_PNG_FILTER_NONE};
  return s;
}

scPngSettings sc_png_libpng_settings(void) {
  scPngSettings s = {6, SC_PNG_FILTER_ADAPTIVE};
  return s;
}

typedef struct Sink {
  FILE *fp;            // a file, or
  unsigned char *data; // a growing buffer
  size_t len, cap;
  bool failed;
  char message[256]; // libpng's error
  jmp_buf jump;
} Sink;

static void on_error(png_structp png, png_const_charp msg) {
  Sink *s = png_get_error_ptr(png);
  snprintf(s->message, sizeof s->message, "%s", msg);
  longjmp(s->jump, 1);
}

static void on_warning(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg; // libpng's warnings do not concern an encoder's output
}

static void on_write(png_structp png, png_bytep data, size_t len) {
  Sink *s = png_get_io_ptr(png);
  if (s->failed)
    return;
  if (s->fp) {
    if (fwrite(data, 1, len, s->fp) != len)
      s->failed = true;
    return;
  }
  if (s->len + len > s->cap) {
    size_t cap = s->cap ? s->cap : 65536;
    while (cap < s->len + len)
      cap *= 2;
    unsigned char *d = realloc(s->data, cap);
    if (!d) {
      s->failed = true;
      return;
    }
    s->data = d;
    s->cap = cap;
  }
  memcpy(s->data + s->len, data, len);
  s->len += len;
}

static void on_flush(png_structp png) { (void)png; }

static bool check_args(int width, int height, size_t stride,
                       const scPngSettings *st, scError *err) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535 ||
      stride < (size_t)width * 3) {
    sc_error_set(err, "PNG: bad image size %d x %d (stride %zu)", width, height,
                 stride);
    return false;
  }
  if (st->level < 0 || st->level > 9 || st->filter < SC_PNG_FILTER_NONE ||
      st->filter > SC_PNG_FILTER_ADAPTIVE) {
    sc_error_set(err,
                 "PNG: bad settings (level %d must be 0..9, filter %d "
                 "0..5)",
                 st->level, (int)st->filter);
    return false;
  }
  return true;
}

// Runs libpng into the sink. Only `s` is touched after a longjmp.
static bool encode(Sink *s, const unsigned char *rgb, int width, int height,
                   size_t stride, const scPngSettings *st) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, s, on_error, on_warning);
  if (!png) {
    snprintf(s->message, sizeof s->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, NULL);
    snprintf(s->message, sizeof s->message, "out of memory");
    return false;
  }
  if (setjmp(s->jump)) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  static const int kFilterMask[] = {PNG_FILTER_NONE,  PNG_FILTER_SUB,
                                    PNG_FILTER_UP,    PNG_FILTER_AVG,
                                    PNG_FILTER_PAETH, PNG_ALL_FILTERS};
  png_set_write_fn(png, s, on_write, on_flush);
  png_set_compression_level(png, st->level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, kFilterMask[st->filter]);
  png_set_compression_buffer_size(png, 1 << 17);
  png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, (png_const_bytep)(rgb + (size_t)y * stride));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  if (s->failed)
    snprintf(s->message, sizeof s->message, "write failed");
  return !s->failed;
}

bool sc_png_encode(const unsigned char *rgb, int width, int height,
                   size_t stride, const scPngSettings *settings,
                   unsigned char **out, size_t *len, scError *err) {
  *out = NULL;
  *len = 0;
  if (!check_args(width, height, stride, settings, err))
    return false;
  Sink *s = calloc(1, sizeof *s);
  if (!s) {
    sc_error_set(err, "PNG: out of memory");
    return false;
  }
  bool ok = encode(s, rgb, width, height, stride, settings);
  if (ok) {
    *out = s->data;
    *len = s->len;
  } else {
    sc_error_set(err, "PNG: %s", s->message);
    free(s->data);
  }
  free(s);
  return ok;
}

bool sc_png_write(const char *path, const unsigned char *rgb, int width,
                  int height, size_t stride, const scPngSettings *settings,
                  scError *err) {
  if (!check_args(width, height, stride, settings, err))
    return false;
  // Only a regular file (or a new one) is replaced; through a symbolic
  // link, the file it names (sidcar/output_file.h).
  char resolved[4096];
  if (!sc_output_resolve(path, NULL, resolved, sizeof resolved, err))
    return false;
  path = resolved;
  size_t n = strlen(path);
  char *tmp = malloc(n + 40);
  Sink *s = calloc(1, sizeof *s);
  if (!tmp || !s) {
    free(tmp);
    free(s);
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  // A temporary name of this process beside the target, created with the
  // usual permissions (open applies the umask; mkstemp would give 0600).
  static _Atomic unsigned counter = 0;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    snprintf(tmp, n + 40, "%s.tmp%ld.%u", path, (long)getpid(), counter++);
    fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      break;
  }
  if (fd < 0 || !(s->fp = fdopen(fd, "wb"))) {
    sc_error_set(err, "%s: cannot create: %s", path, strerror(errno));
    if (fd >= 0) {
      close(fd);
      unlink(tmp);
    }
    free(tmp);
    free(s);
    return false;
  }
  bool ok = encode(s, rgb, width, height, stride, settings);
  char why[256];
  snprintf(why, sizeof why, "%s", ok ? "" : s->message);
  if (fclose(s->fp) != 0 && ok) {
    ok = false;
    snprintf(why, sizeof why, "%s", strerror(errno));
  }
  free(s);
  struct stat st;
  if (ok && lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    ok = false;
    snprintf(why, sizeof why, "it is no longer a regular file");
  }
  if (ok && rename(tmp, path) != 0) {
    ok = false;
    snprintf(why, sizeof why, "%s", strerror(errno));
  }
  if (!ok) {
    unlink(tmp);
    sc_error_set(err, "%s: cannot write: %s", path, why);
  }
  free(tmp);
  return ok;
}
