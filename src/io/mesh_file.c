// Mesh files: STL (binary and ASCII) and Wavefront OBJ, into triangle
// soups with normals, for the simulation's collision meshes: small loaders
// that keep the core free of C++ dependencies (the renderer reads meshes
// through assimp: docs/render.md). Where a file has no usable normals (STL's are
// often zero or wrong; OBJ may have none) they are computed: faces that
// meet at less than kCreaseDeg share smoothed vertex normals, sharper
// edges stay sharp.
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "sidcar/mesh_file.h"

static const double kCreaseDeg = 40.0;
// Files larger than this are refused rather than read (a mistake, not a
// mesh to draw at a frame rate).
static const size_t kMaxFileBytes = (size_t)1 << 30;
static const size_t kMaxTriangles = (size_t)50 * 1000 * 1000;
static const uint32_t kMaxShared = 512;

// --- building the soup ----------------------------------------------------

typedef struct Soup {
  float *pos; // 9 floats a triangle
  float *nrm; // 9 floats a triangle, or NULL: compute
  size_t ntri, cap;
  bool has_normals; // every triangle so far came with normals
} Soup;

static bool soup_add(Soup *s, const float p[9], const float *n) {
  if (s->ntri >= kMaxTriangles)
    return false;
  if (s->ntri == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 256;
    float *pos = realloc(s->pos, cap * 9 * sizeof *pos);
    if (!pos)
      return false;
    s->pos = pos;
    float *nrm = realloc(s->nrm, cap * 9 * sizeof *nrm);
    if (!nrm)
      return false;
    s->nrm = nrm;
    s->cap = cap;
  }
  if (s->ntri == 0)
    s->has_normals = (n != NULL);
  if (!n)
    s->has_normals = false;
  memcpy(s->pos + s->ntri * 9, p, 9 * sizeof *p);
  if (n)
    memcpy(s->nrm + s->ntri * 9, n, 9 * sizeof *n);
  else
    memset(s->nrm + s->ntri * 9, 0, 9 * sizeof *n);
  s->ntri++;
  return true;
}

static void soup_free(Soup *s) {
  free(s->pos);
  free(s->nrm);
  memset(s, 0, sizeof *s);
}

// Face normal scaled by twice the triangle's area (unit() makes it one).
static void face_normal(const float *p, double n[3]) {
  double a[3], b[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = (double)p[3 + i] - p[i];
    b[i] = (double)p[6 + i] - p[i];
  }
  n[0] = a[1] * b[2] - a[2] * b[1];
  n[1] = a[2] * b[0] - a[0] * b[2];
  n[2] = a[0] * b[1] - a[1] * b[0];
}

static void unit(double n[3]) {
  double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0.0 && isfinite(len)) {
    for (int i = 0; i < 3; ++i)
      n[i] /= len;
  } else {
    n[0] = n[1] = 0.0;
    n[2] = 1.0;
  }
}

static uint64_t hash_position(const float *p) {
  uint32_t bits[3];
  memcpy(bits, p, sizeof bits);
  uint64_t h = 1469598103934665603u;
  for (int i = 0; i < 3; ++i) {
    float x = p[i];
    if (x == 0.0f)
      bits[i] = 0; // +0 and -0 are the same point
    h = (h ^ bits[i]) * 1099511628211u;
  }
  return h ^ (h >> 29);
}

// Smoothed normals across edges flatter than kCreaseDeg: vertices at the
// same position are welded (a hash table), then each corner averages the
// normals of the faces at its position that lie within the crease angle of
// its own face, each weighted by the face's angle at that corner (so that
// a quad split in two counts once, not twice).
static bool smooth_normals(Soup *s) {
  size_t nv = s->ntri * 3;
  double *fn = malloc(s->ntri * 3 * sizeof *fn); // unit face normals
  double *angle = malloc(nv * sizeof *angle);    // at each corner
  size_t cap = 16;
  while (cap < 2 * nv)
    cap *= 2;
  int64_t *table = malloc(cap * sizeof *table); // corner index or -1
  uint32_t *weld = malloc(nv * sizeof *weld);   // corner -> position id
  uint32_t *count = NULL, *start = NULL, *list = NULL;
  bool ok = fn && angle && table && weld;
  if (!ok)
    goto done;
  for (size_t t = 0; t < s->ntri; ++t) {
    face_normal(s->pos + t * 9, fn + t * 3);
    unit(fn + t * 3);
    for (int k = 0; k < 3; ++k) {
      const float *a = s->pos + t * 9 + 3 * k,
                  *b = s->pos + t * 9 + 3 * ((k + 1) % 3),
                  *c = s->pos + t * 9 + 3 * ((k + 2) % 3);
      double u[3], v[3];
      for (int i = 0; i < 3; ++i) {
        u[i] = (double)b[i] - a[i];
        v[i] = (double)c[i] - a[i];
      }
      double uu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      double vv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      double cosang =
          uu > 0 && vv > 0
              ? (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (uu * vv)
              : 1.0;
      angle[t * 3 + k] = acos(cosang < -1.0  ? -1.0
                              : cosang > 1.0 ? 1.0
                                             : cosang);
    }
  }
  for (size_t i = 0; i < cap; ++i)
    table[i] = -1;
  uint32_t npos = 0;
  uint32_t *first = malloc(nv * sizeof *first); // position id -> a corner
  if (!first) {
    ok = false;
    goto done;
  }
  for (size_t c = 0; c < nv; ++c) {
    const float *p = s->pos + c * 3;
    size_t slot = hash_position(p) & (cap - 1);
    for (;;) {
      if (table[slot] < 0) {
        table[slot] = (int64_t)c;
        first[npos] = (uint32_t)c;
        weld[c] = npos++;
        break;
      }
      const float *q = s->pos + (size_t)table[slot] * 3;
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        weld[c] = weld[table[slot]];
        break;
      }
      slot = (slot + 1) & (cap - 1);
    }
  }
  free(first);
  // Corners by position (counting sort).
  count = calloc(npos + 1, sizeof *count);
  start = malloc((npos + 1) * sizeof *start);
  list = malloc(nv * sizeof *list);
  ok = count && start && list;
  if (!ok)
    goto done;
  for (size_t c = 0; c < nv; ++c)
    count[weld[c]]++;
  start[0] = 0;
  for (uint32_t i = 0; i < npos; ++i)
    start[i + 1] = start[i] + count[i];
  memset(count, 0, (npos + 1) * sizeof *count);
  for (size_t c = 0; c < nv; ++c)
    list[start[weld[c]] + count[weld[c]]++] = (uint32_t)c;
  double crease = cos(kCreaseDeg * M_PI / 180.0);
  for (size_t c = 0; c < nv; ++c) {
    size_t t = c / 3;
    const double *own = fn + t * 3;
    double sum[3] = {0, 0, 0};
    uint32_t w = weld[c];
    // A point shared by very many corners (a degenerate file) keeps its
    // face normals, so that the work stays linear.
    uint32_t end =
        start[w + 1] - start[w] > kMaxShared ? start[w] : start[w + 1];
    for (uint32_t k = start[w]; k < end; ++k) {
      size_t u = list[k] / 3;
      const double *o = fn + u * 3;
      if (u == t || o[0] * own[0] + o[1] * own[1] + o[2] * own[2] >= crease)
        for (int i = 0; i < 3; ++i)
          sum[i] += o[i] * angle[list[k]];
    }
    if (!(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2] > 0.0))
      for (int i = 0; i < 3; ++i)
        sum[i] = own[i];
    unit(sum);
    for (int i = 0; i < 3; ++i)
      s->nrm[c * 3 + i] = (float)sum[i];
  }
done:
  free(fn);
  free(angle);
  free(table);
  free(weld);
  free(count);
  free(start);
  free(list);
  return ok;
}

static bool soup_finish(Soup *s, const char *name, scTriMesh *out,
                        scError *err) {
  if (s->ntri == 0) {
    sc_error_set(err, "%s: no triangles", name);
    soup_free(s);
    return false;
  }
  if (!s->has_normals && !smooth_normals(s)) {
    sc_error_set(err, "%s: out of memory for %zu triangles", name, s->ntri);
    soup_free(s);
    return false;
  }
  out->ntri = s->ntri;
  out->vn = malloc(s->ntri * 18 * sizeof *out->vn);
  if (!out->vn) {
    sc_error_set(err, "%s: out of memory for %zu triangles", name, s->ntri);
    soup_free(s);
    return false;
  }
  for (size_t v = 0; v < s->ntri * 3; ++v) {
    memcpy(out->vn + v * 6, s->pos + v * 3, 3 * sizeof(float));
    double n[3] = {s->nrm[v * 3], s->nrm[v * 3 + 1], s->nrm[v * 3 + 2]};
    unit(n);
    for (int i = 0; i < 3; ++i)
      out->vn[v * 6 + 3 + i] = (float)n[i];
  }
  soup_free(s);
  sc_mesh_bounds(out);
  return true;
}

// --- STL ------------------------------------------------------------------

static uint32_t le32(const unsigned char *p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
         (uint32_t)p[3] << 24;
}

static float lefloat(const unsigned char *p) {
  uint32_t u = le32(p);
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

static bool stl_binary(const char *name, const unsigned char *d, scTriMesh *out,
                       scError *err) {
  uint32_t n = le32(d + 80);
  Soup s = {0};
  for (uint32_t t = 0; t < n; ++t) {
    const unsigned char *rec = d + 84 + (size_t)t * 50;
    float p[9];
    for (int i = 0; i < 9; ++i) {
      p[i] = lefloat(rec + 12 + 4 * i);
      if (!isfinite(p[i])) {
        sc_error_set(err, "%s: triangle %u has a non-finite vertex", name, t);
        soup_free(&s);
        return false;
      }
    }
    if (!soup_add(&s, p, NULL)) {
      sc_error_set(err, "%s: out of memory at triangle %u", name, t);
      soup_free(&s);
      return false;
    }
  }
  return soup_finish(&s, name, out, err);
}

// Reads the next whitespace-separated word of text; tracks the line.
static const char *word(const char **cur, int *line, size_t *len) {
  const char *p = *cur;
  while (*p && isspace((unsigned char)*p)) {
    if (*p == '\n')
      ++*line;
    ++p;
  }
  const char *w = p;
  while (*p && !isspace((unsigned char)*p))
    ++p;
  *len = (size_t)(p - w);
  *cur = p;
  return *len ? w : NULL;
}

static bool is_word(const char *w, size_t len, const char *lit) {
  return w && len == strlen(lit) && strncasecmp(w, lit, len) == 0;
}

static bool stl_ascii(const char *name, const char *text, scTriMesh *out,
                      scError *err) {
  Soup s = {0};
  int line = 1;
  const char *cur = text;
  size_t len;
  const char *w;
  float poly[3 * 64];
  int nvert = 0;
  bool in_loop = false;
  while ((w = word(&cur, &line, &len))) {
    if (is_word(w, len, "vertex")) {
      if (!in_loop) {
        sc_error_set(err, "%s:%d: 'vertex' outside 'outer loop'", name, line);
        goto fail;
      }
      if (nvert == 64) {
        sc_error_set(err, "%s:%d: facet with more than 64 vertices", name,
                     line);
        goto fail;
      }
      for (int i = 0; i < 3; ++i) {
        size_t nl;
        const char *num = word(&cur, &line, &nl);
        char buf[64];
        char *end = NULL;
        double x = NAN;
        if (num && nl < sizeof buf) {
          memcpy(buf, num, nl);
          buf[nl] = 0;
          x = strtod(buf, &end);
          if (*end)
            x = NAN;
        }
        if (!isfinite(x)) {
          sc_error_set(err, "%s:%d: 'vertex' needs three finite numbers", name,
                       line);
          goto fail;
        }
        poly[nvert * 3 + i] = (float)x;
      }
      ++nvert;
    } else if (is_word(w, len, "loop")) {
      in_loop = true;
      nvert = 0;
    } else if (is_word(w, len, "endloop")) {
      if (nvert < 3) {
        sc_error_set(err, "%s:%d: facet with %d vertices (needs 3)", name, line,
                     nvert);
        goto fail;
      }
      for (int k = 1; k + 1 < nvert; ++k) {
        float p[9];
        memcpy(p, poly, 3 * sizeof *p);
        memcpy(p + 3, poly + 3 * k, 6 * sizeof *p);
        if (!soup_add(&s, p, NULL)) {
          sc_error_set(err, "%s:%d: out of memory", name, line);
          goto fail;
        }
      }
      in_loop = false;
    } else if (is_word(w, len, "solid")) {
      // The name runs to the end of the line.
      while (*cur && *cur != '\n')
        ++cur;
    }
    // facet, normal (and its numbers), outer, endfacet, endsolid: skipped.
  }
  if (in_loop) {
    sc_error_set(err, "%s:%d: file ends inside a facet", name, line);
    goto fail;
  }
  return soup_finish(&s, name, out, err);
fail:
  soup_free(&s);
  return false;
}

static bool starts_with_solid(const unsigned char *d, size_t len) {
  size_t i = 0;
  while (i < len && isspace(d[i]))
    ++i;
  return len - i >= 5 && strncasecmp((const char *)d + i, "solid", 5) == 0;
}

// A binary STL can begin with "solid" too: the size decides first.
static bool stl_load(const char *name, const unsigned char *d, size_t len,
                     const char *text, scTriMesh *out, scError *err) {
  if (len >= 84) {
    uint64_t n = le32(d + 80);
    if (84 + 50 * n == len)
      return stl_binary(name, d, out, err);
    if (!starts_with_solid(d, len) && 84 + 50 * n <= len)
      return stl_binary(name, d, out, err); // trailing bytes: ignored
  }
  if (starts_with_solid(d, len))
    return stl_ascii(name, text, out, err);
  sc_error_set(err,
               "%s: not an STL file (neither ASCII 'solid' nor a "
               "binary triangle count that fits its size)",
               name);
  return false;
}

// --- OBJ ------------------------------------------------------------------

typedef struct Vec3s {
  float *v;
  size_t n, cap;
} Vec3s;

static bool vec3s_add(Vec3s *a, const float x[3]) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 256;
    float *v = realloc(a->v, cap * 3 * sizeof *v);
    if (!v)
      return false;
    a->v = v;
    a->cap = cap;
  }
  memcpy(a->v + a->n * 3, x, 3 * sizeof *x);
  a->n++;
  return true;
}

// One index of a face corner: 1-based, or negative from the end; 0 when
// absent. Returns false on a malformed number.
static bool obj_index(const char **p, long *out) {
  if (**p == '/' || **p == 0 || isspace((unsigned char)**p)) {
    *out = 0;
    return true;
  }
  char *end;
  errno = 0;
  long v = strtol(*p, &end, 10);
  if (end == *p || errno == ERANGE || v == 0)
    return false;
  *p = end;
  *out = v;
  return true;
}

static bool resolve(long idx, size_t n, size_t *out) {
  if (idx > 0 && (size_t)idx <= n) {
    *out = (size_t)idx - 1;
    return true;
  }
  if (idx < 0 && (size_t)(-idx) <= n) {
    *out = n - (size_t)(-idx);
    return true;
  }
  return false;
}

static bool obj_load(const char *name, char *text, scTriMesh *out,
                     scError *err) {
  Vec3s pos = {0}, nrm = {0};
  Soup s = {0};
  int line = 0;
  bool ok = false;
  enum { kMaxCorners = 256 };
  size_t cv[kMaxCorners], cn[kMaxCorners];
  for (char *cur = text; *cur;) {
    char *eol = strchr(cur, '\n');
    char *next = eol ? eol + 1 : cur + strlen(cur);
    if (eol)
      *eol = 0;
    ++line;
    char *p = cur;
    cur = next;
    while (*p == ' ' || *p == '\t')
      ++p;
    if ((p[0] == 'v' && (p[1] == ' ' || p[1] == '\t')) ||
        (p[0] == 'v' && p[1] == 'n' && (p[2] == ' ' || p[2] == '\t'))) {
      bool normal = p[1] == 'n';
      p += normal ? 2 : 1;
      float x[3];
      for (int i = 0; i < 3; ++i) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v)) {
          sc_error_set(err, "%s:%d: '%s' needs three finite numbers", name,
                       line, normal ? "vn" : "v");
          goto done;
        }
        x[i] = (float)v;
        p = end;
      }
      if (!vec3s_add(normal ? &nrm : &pos, x)) {
        sc_error_set(err, "%s:%d: out of memory", name, line);
        goto done;
      }
    } else if (p[0] == 'f' && (p[1] == ' ' || p[1] == '\t')) {
      p += 1;
      int n = 0;
      bool all_normals = true;
      for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
          ++p;
        if (!*p || *p == '#')
          break;
        if (n == kMaxCorners) {
          sc_error_set(err, "%s:%d: face with more than %d corners", name, line,
                       kMaxCorners);
          goto done;
        }
        const char *q = p;
        long iv = 0, it = 0, in = 0;
        bool good = obj_index(&q, &iv) && iv != 0;
        if (good && *q == '/') {
          ++q;
          good = obj_index(&q, &it);
          if (good && *q == '/') {
            ++q;
            good = obj_index(&q, &in);
          }
        }
        if (good && *q && !isspace((unsigned char)*q))
          good = false;
        if (!good || !resolve(iv, pos.n, &cv[n])) {
          sc_error_set(err,
                       "%s:%d: bad face corner (a vertex index 1..%zu "
                       "or -1..-%zu is needed)",
                       name, line, pos.n, pos.n);
          goto done;
        }
        if (in == 0) {
          all_normals = false;
        } else if (!resolve(in, nrm.n, &cn[n])) {
          sc_error_set(err, "%s:%d: normal index %ld out of range (1..%zu)",
                       name, line, in, nrm.n);
          goto done;
        }
        ++n;
        p = (char *)q;
      }
      if (n < 3) {
        sc_error_set(err, "%s:%d: face with %d corners (needs 3)", name, line,
                     n);
        goto done;
      }
      for (int k = 1; k + 1 < n; ++k) {
        int corner[3] = {0, k, k + 1};
        float tp[9], tn[9];
        for (int c = 0; c < 3; ++c) {
          memcpy(tp + 3 * c, pos.v + 3 * cv[corner[c]], 3 * sizeof(float));
          if (all_normals)
            memcpy(tn + 3 * c, nrm.v + 3 * cn[corner[c]], 3 * sizeof(float));
        }
        if (!soup_add(&s, tp, all_normals ? tn : NULL)) {
          sc_error_set(err, "%s:%d: out of memory", name, line);
          goto done;
        }
      }
    }
    // vt, o, g, s, usemtl, mtllib, l, p, comments: not needed to draw.
  }
  ok = true;
done:
  free(pos.v);
  free(nrm.v);
  if (!ok) {
    soup_free(&s);
    return false;
  }
  return soup_finish(&s, name, out, err);
}

// --- entry points -----------------------------------------------------------

static const char *extension(const char *name) {
  const char *slash = strrchr(name, '/');
  const char *dot = strrchr(slash ? slash : name, '.');
  return dot ? dot + 1 : "";
}

bool sc_mesh_load_memory(const char *name, const unsigned char *data,
                                size_t len, scTriMesh *out, scError *err) {
  memset(out, 0, sizeof *out);
  const char *ext = extension(name);
  bool stl = strcasecmp(ext, "stl") == 0, obj = strcasecmp(ext, "obj") == 0;
  if (!stl && !obj) {
    if (*ext)
      sc_error_set(err,
                   "%s: mesh format '.%s' is not supported (STL and "
                   "OBJ are)",
                   name, ext);
    else
      sc_error_set(err, "%s: mesh file has no extension (.stl or .obj)", name);
    return false;
  }
  // The text parsers want a terminated string they may write into.
  char *text = malloc(len + 1);
  if (!text) {
    sc_error_set(err, "%s: out of memory (%zu bytes)", name, len);
    return false;
  }
  memcpy(text, data, len);
  text[len] = 0;
  if (obj && memchr(data, 0, len)) {
    sc_error_set(err, "%s: not a text OBJ file (it has NUL bytes)", name);
    free(text);
    return false;
  }
  bool ok = stl ? stl_load(name, data, len, text, out, err)
                : obj_load(name, text, out, err);
  free(text);
  return ok;
}

bool sc_mesh_load(const char *path, scTriMesh *out, scError *err) {
  memset(out, 0, sizeof *out);
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    sc_error_set(err, "%s: cannot open: %s", path, strerror(errno));
    return false;
  }
  unsigned char *data = NULL;
  size_t len = 0, cap = 0;
  bool ok = true;
  for (;;) {
    if (len == cap) {
      if (cap >= kMaxFileBytes) {
        sc_error_set(err, "%s: larger than %zu MiB", path, kMaxFileBytes >> 20);
        ok = false;
        break;
      }
      cap = cap ? 2 * cap : 65536;
      unsigned char *d = realloc(data, cap);
      if (!d) {
        sc_error_set(err, "%s: out of memory", path);
        ok = false;
        break;
      }
      data = d;
    }
    size_t got = fread(data + len, 1, cap - len, fp);
    len += got;
    if (got == 0) {
      if (ferror(fp)) {
        sc_error_set(err, "%s: read error", path);
        ok = false;
      }
      break;
    }
  }
  fclose(fp);
  if (ok)
    ok = sc_mesh_load_memory(path, data ? data : (unsigned char *)"",
                                    len, out, err);
  free(data);
  return ok;
}

void sc_mesh_bounds(scTriMesh *m) {
  for (int i = 0; i < 3; ++i) {
    m->lo[i] = m->ntri ? INFINITY : 0.0;
    m->hi[i] = m->ntri ? -INFINITY : 0.0;
  }
  for (size_t v = 0; v < m->ntri * 3; ++v)
    for (int i = 0; i < 3; ++i) {
      double x = m->vn[v * 6 + i];
      if (x < m->lo[i])
        m->lo[i] = x;
      if (x > m->hi[i])
        m->hi[i] = x;
    }
}

void sc_mesh_free(scTriMesh *m) {
  if (!m)
    return;
  free(m->vn);
  m->vn = NULL;
  m->ntri = 0;
}
