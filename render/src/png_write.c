// PNG encoding through libpng (and its zlib), libdeflate or ISA-L's igzip,
// to memory or to a file that appears whole. The settings (compressor,
// level, row filter) were chosen by measurement: see docs/render.md and
// bench/render_bench.c.
#include <errno.h>
#include <fcntl.h>
#include <isa-l/igzip_lib.h>
#include <libdeflate.h>
#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sidcar/output_file.h"

#include "render_internal.h"

scPngSettings sc_png_default_settings(void) {
  scPngSettings s = {1, SC_PNG_FILTER_NONE, SC_PNG_ISAL};
  return s;
}

scPngSettings sc_png_libpng_settings(void) {
  scPngSettings s = {6, SC_PNG_FILTER_ADAPTIVE, SC_PNG_LIBPNG};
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

bool sc_png_check_settings(const scPngSettings *st, char *why, size_t cap) {
  int top = st->deflater == SC_PNG_ISAL ? ISAL_DEF_MAX_LEVEL : 9;
  if (st->deflater != SC_PNG_LIBPNG && st->deflater != SC_PNG_LIBDEFLATE &&
      st->deflater != SC_PNG_ISAL) {
    snprintf(why, cap, "deflater %d must be 0..2", (int)st->deflater);
    return false;
  }
  if (st->level < 0 || st->level > top) {
    snprintf(why, cap, "level %d must be 0..%d for this deflater", st->level,
             top);
    return false;
  }
  if (st->filter < SC_PNG_FILTER_NONE || st->filter > SC_PNG_FILTER_ADAPTIVE) {
    snprintf(why, cap, "filter %d must be 0..5", (int)st->filter);
    return false;
  }
  if (st->deflater != SC_PNG_LIBPNG && st->filter == SC_PNG_FILTER_ADAPTIVE) {
    snprintf(why, cap, "adaptive filtering is libpng's; with libdeflate or "
                       "ISA-L choose a fixed filter");
    return false;
  }
  return true;
}

static bool check_args(int width, int height, size_t stride,
                       const scPngSettings *st, scError *err) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535 ||
      stride < (size_t)width * 3) {
    sc_error_set(err, "PNG: bad image size %d x %d (stride %zu)", width, height,
                 stride);
    return false;
  }
  char why[160];
  if (!sc_png_check_settings(st, why, sizeof why)) {
    sc_error_set(err, "PNG: bad settings (%s)", why);
    return false;
  }
  return true;
}

// --- libdeflate, ISA-L: the PNG's chunks written here, the image data
// compressed whole (PNG 1.2, ISO/IEC 15948: signature, IHDR, one IDAT,
// IEND).

static void put_be32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)(v >> 24);
  p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8);
  p[3] = (unsigned char)v;
}

static unsigned paeth(int a, int b, int c) {
  int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
  return (unsigned)(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// Row y filtered into out (its filter byte first); prev is row y - 1 or
// NULL for the first.
static void filter_row(const unsigned char *row, const unsigned char *prev,
                       size_t n, scPngFilter f, unsigned char *out) {
  out[0] = (unsigned char)f;
  unsigned char *o = out + 1;
  switch (f) {
  case SC_PNG_FILTER_SUB:
    for (size_t i = 0; i < n; ++i)
      o[i] = (unsigned char)(row[i] - (i >= 3 ? row[i - 3] : 0));
    break;
  case SC_PNG_FILTER_UP:
    for (size_t i = 0; i < n; ++i)
      o[i] = (unsigned char)(row[i] - (prev ? prev[i] : 0));
    break;
  case SC_PNG_FILTER_AVG:
    for (size_t i = 0; i < n; ++i) {
      unsigned a = i >= 3 ? row[i - 3] : 0, b = prev ? prev[i] : 0;
      o[i] = (unsigned char)(row[i] - ((a + b) >> 1));
    }
    break;
  case SC_PNG_FILTER_PAETH:
    for (size_t i = 0; i < n; ++i) {
      int a = i >= 3 ? row[i - 3] : 0, b = prev ? prev[i] : 0,
          c = prev && i >= 3 ? prev[i - 3] : 0;
      o[i] = (unsigned char)(row[i] - paeth(a, b, c));
    }
    break;
  default:
    memcpy(o, row, n);
    break;
  }
}

// Grows a scratch buffer to n bytes.
static bool reserve(unsigned char **buf, size_t *cap, size_t n) {
  if (*cap >= n)
    return true;
  unsigned char *b = realloc(*buf, n);
  if (!b)
    return false;
  *buf = b;
  *cap = n;
  return true;
}

void sc_png_scratch_free(scPngScratch *s) {
  free(s->raw);
  free(s->png);
  free(s->isal_level_buf);
  libdeflate_free_compressor(s->compressor);
  memset(s, 0, sizeof *s);
}

// The zlib stream of raw[0..nraw) at out (cap bytes): its length, 0 if it
// did not fit or the compressor could not be made (message set).
static size_t compress_libdeflate(const unsigned char *raw, size_t nraw,
                                  int level, scPngScratch *s,
                                  unsigned char *out, size_t cap,
                                  char *message, size_t mcap) {
  if (s->compressor && s->level != level) {
    libdeflate_free_compressor(s->compressor);
    s->compressor = NULL;
  }
  if (!s->compressor) {
    s->compressor = libdeflate_alloc_compressor(level);
    s->level = level;
  }
  size_t n = s->compressor
                 ? libdeflate_zlib_compress(s->compressor, raw, nraw, out, cap)
                 : 0;
  if (n == 0)
    snprintf(message, mcap, "libdeflate could not compress the image");
  return n;
}

// ISA-L's level buffer (its hash table and tokens) by level; the
// library's default sizes.
static size_t isal_level_buf_size(int level) {
  static const size_t size[ISAL_DEF_MAX_LEVEL + 1] = {
      ISAL_DEF_LVL0_DEFAULT, ISAL_DEF_LVL1_DEFAULT, ISAL_DEF_LVL2_DEFAULT,
      ISAL_DEF_LVL3_DEFAULT};
  return size[level];
}

static size_t compress_isal(const unsigned char *raw, size_t nraw, int level,
                            scPngScratch *s, unsigned char *out, size_t cap,
                            char *message, size_t mcap) {
  size_t need = isal_level_buf_size(level);
  if (need > 0 && !reserve(&s->isal_level_buf, &s->isal_level_cap, need)) {
    snprintf(message, mcap, "out of memory");
    return 0;
  }
  // Stateless: one call, the whole image; its hash tables are reset at the
  // start, so the output depends on the input and the level only.
  struct isal_zstream z;
  isal_deflate_stateless_init(&z);
  z.level = (uint32_t)level;
  z.level_buf = need > 0 ? s->isal_level_buf : NULL;
  z.level_buf_size = (uint32_t)need;
  z.gzip_flag = IGZIP_ZLIB;
  z.end_of_stream = 1;
  z.flush = NO_FLUSH;
  z.next_in = (uint8_t *)raw;
  z.avail_in = (uint32_t)nraw;
  z.next_out = out;
  z.avail_out = (uint32_t)cap;
  int rc = isal_deflate_stateless(&z);
  if (rc != COMP_OK) {
    snprintf(message, mcap, "ISA-L could not compress the image (error %d)",
             rc);
    return 0;
  }
  return (size_t)z.total_out;
}

// A bound on the zlib stream of n bytes from either compressor: the data
// stored, with a block header of 5 bytes each 5 000 bytes (libdeflate's
// shortest block; ISA-L's stored blocks are 65 535), the zlib header and
// check, and room for a Huffman header (ISA-L's at most 328 bytes).
static size_t zlib_bound(size_t n) { return n + 5 * (n / 5000 + 1) + 1024; }

// The whole PNG in s->png (*len bytes), the buffers and the compressor
// kept for the next image.
static bool encode_whole(const unsigned char *rgb, int width, int height,
                         size_t stride, bool png_rows, const scPngSettings *st,
                         scPngScratch *s, size_t *len, char *message,
                         size_t cap) {
  size_t row = (size_t)width * 3, nraw = (row + 1) * (size_t)height;
  size_t bound = zlib_bound(nraw);
  enum { kHead = 8 + 25 + 8, kTail = 4 + 12 }; // signature, IHDR, IDAT head
  // the PNG's rows already: compressed where they lie (a copy of a
  // 1280 x 720 frame is 0.27 ms)
  bool in_place =
      png_rows && st->filter == SC_PNG_FILTER_NONE && stride == row + 1;
  if (bound >= 0x7fffffffu - kHead - kTail ||
      (!in_place && !reserve(&s->raw, &s->raw_cap, nraw)) ||
      !reserve(&s->png, &s->png_cap, kHead + bound + kTail)) {
    snprintf(message, cap, "out of memory");
    return false;
  }
  const unsigned char *raw = in_place ? rgb - 1 : s->raw;
  unsigned char *png = s->png;
  if (!in_place)
    for (int y = 0; y < height; ++y)
      filter_row(rgb + (size_t)y * stride,
                 y ? rgb + (size_t)(y - 1) * stride : NULL, row, st->filter,
                 s->raw + (size_t)y * (row + 1));
  size_t n = st->deflater == SC_PNG_ISAL
                 ? compress_isal(raw, nraw, st->level, s, png + kHead, bound,
                                 message, cap)
                 : compress_libdeflate(raw, nraw, st->level, s, png + kHead,
                                       bound, message, cap);
  if (n == 0) return false;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a,
                                       '\n'};
  memcpy(png, sig, 8);
  unsigned char *h = png + 8;
  put_be32(h, 13);
  memcpy(h + 4, "IHDR", 4);
  put_be32(h + 8, (uint32_t)width);
  put_be32(h + 12, (uint32_t)height);
  h[16] = 8; // bits a sample
  h[17] = 2; // RGB
  h[18] = h[19] = h[20] = 0; // deflate, adaptive-per-row filtering, no interlace
  put_be32(h + 21, (uint32_t)libdeflate_crc32(0, h + 4, 17));
  unsigned char *d = png + 8 + 25;
  put_be32(d, (uint32_t)n);
  memcpy(d + 4, "IDAT", 4);
  put_be32(d + 8 + n, (uint32_t)libdeflate_crc32(0, d + 4, 4 + n));
  unsigned char *e = d + 12 + n;
  put_be32(e, 0);
  memcpy(e + 4, "IEND", 4);
  put_be32(e + 8, (uint32_t)libdeflate_crc32(0, e + 4, 4));
  *len = (size_t)(e + 12 - png);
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
  if (settings->deflater != SC_PNG_LIBPNG) {
    char why[256];
    scPngScratch scratch = {0};
    bool ok = encode_whole(rgb, width, height, stride, false, settings,
                           &scratch, len, why, sizeof why);
    if (ok) {
      *out = scratch.png; // the caller's now
      scratch.png = NULL;
    } else {
      *len = 0;
      sc_error_set(err, "PNG: %s", why);
    }
    sc_png_scratch_free(&scratch);
    return ok;
  }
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
  scPngScratch scratch = {0};
  bool ok = sc_png_write_with(path, rgb, width, height, stride, false,
                              settings, &scratch, err);
  sc_png_scratch_free(&scratch);
  return ok;
}

bool sc_png_write_with(const char *path, const unsigned char *rgb, int width,
                       int height, size_t stride, bool png_rows,
                       const scPngSettings *settings, scPngScratch *scratch,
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
  bool ok;
  char why[256] = "";
  if (settings->deflater != SC_PNG_LIBPNG) {
    size_t len = 0;
    ok = encode_whole(rgb, width, height, stride, png_rows, settings, scratch,
                      &len, why, sizeof why);
    if (ok && fwrite(scratch->png, 1, len, s->fp) != len) {
      ok = false;
      snprintf(why, sizeof why, "write failed");
    }
  } else {
    ok = encode(s, rgb, width, height, stride, settings);
    snprintf(why, sizeof why, "%s", ok ? "" : s->message);
  }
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
