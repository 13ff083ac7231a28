// The loader's shared helpers: messages, diagnostics, growing arrays, the
// name index (see loader.h).
#include "loader.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const sc_joint_type_names[] = {
    "fixed", "revolute", "continuous", "prismatic", "floating", "planar"};

static void vformat(char *buf, size_t cap, const scLoader *ld, int line,
                    const char *fmt, va_list ap) {
  int n = line > 0 ? snprintf(buf, cap, "%s:%d: ", ld->file, line)
                   : snprintf(buf, cap, "%s: ", ld->file);
  if (n < 0) n = 0;
  if ((size_t)n < cap) vsnprintf(buf + n, cap - (size_t)n, fmt, ap);
}

bool sc_ld_error(scLoader *ld, int line, const char *fmt, ...) {
  if (!ld->err) return false;
  va_list ap;
  va_start(ap, fmt);
  vformat(ld->err->message, sizeof ld->err->message, ld, line, fmt, ap);
  va_end(ap);
  return false;
}

bool sc_ld_oom(scLoader *ld) {
  return sc_ld_error(ld, 0, "out of memory");
}

bool sc_ld_warn(scLoader *ld, int line, bool blocks_run, const char *fmt,
                ...) {
  scModel *m = ld->m;
  char buf[sizeof ld->err->message];
  va_list ap;
  va_start(ap, fmt);
  vformat(buf, sizeof buf, ld, line, fmt, ap);
  va_end(ap);
  char *msg = sc_ld_strdup(ld, buf);
  if (!msg) return false;
  int n = m->ndiag;
  int *lines = realloc(ld->diag_line, (size_t)(n + 1) * sizeof *lines);
  if (lines) ld->diag_line = lines;
  scDiagnostic *d = lines ? sc_ld_push(ld, &m->diag, &m->ndiag, sizeof *d)
                          : NULL;
  if (!d) {
    free(msg);
    return sc_ld_oom(ld);
  }
  d->message = msg;
  d->blocks_run = blocks_run;
  ld->diag_line[n] = line;
  return true;
}

char *sc_ld_strdup(scLoader *ld, const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (!d) {
    sc_ld_oom(ld);
    return NULL;
  }
  memcpy(d, s, n);
  return d;
}

void *sc_ld_push(scLoader *ld, void *array_ptr, int *count, size_t size) {
  void **array = array_ptr;
  char *grown = realloc(*array, (size_t)(*count + 1) * size);
  if (!grown) {
    sc_ld_oom(ld);
    return NULL;
  }
  *array = grown;
  void *e = grown + (size_t)*count * size;
  memset(e, 0, size);
  ++*count;
  return e;
}

// --- name index -------------------------------------------------------------

typedef struct Entry {
  const char *name;
  int index;
} Entry;

static int entry_cmp(const void *a, const void *b) {
  const Entry *x = a, *y = b;
  int c = strcmp(x->name, y->name);
  if (c) return c;
  return (x->index > y->index) - (x->index < y->index);
}

bool sc_names_build(scNameIndex *ix, const char *const *names, int n,
                    int *dup_first, int *dup_second) {
  memset(ix, 0, sizeof *ix);
  if (dup_first) *dup_first = -1;
  if (dup_second) *dup_second = -1;
  if (n <= 0) return true;
  Entry *e = malloc((size_t)n * sizeof *e);
  ix->name = malloc((size_t)n * sizeof *ix->name);
  ix->index = malloc((size_t)n * sizeof *ix->index);
  if (!e || !ix->name || !ix->index) {
    free(e);
    sc_names_free(ix);
    return false;
  }
  for (int i = 0; i < n; ++i) {
    e[i].name = names[i];
    e[i].index = i;
  }
  qsort(e, (size_t)n, sizeof *e, entry_cmp);
  int best = -1;
  for (int i = 0; i < n; ++i) {
    ix->name[i] = e[i].name;
    ix->index[i] = e[i].index;
    if (i > 0 && strcmp(e[i].name, e[i - 1].name) == 0 &&
        (i < 2 || strcmp(e[i - 1].name, e[i - 2].name) != 0) &&
        (best < 0 || e[i].index < e[best].index))
      best = i;
  }
  if (best >= 0) {
    if (dup_first) *dup_first = e[best - 1].index;
    if (dup_second) *dup_second = e[best].index;
  }
  ix->n = n;
  free(e);
  return true;
}

int sc_names_find(const scNameIndex *ix, const char *name) {
  int lo = 0, hi = ix->n - 1;
  while (lo <= hi) {
    int mid = lo + (hi - lo) / 2;
    int c = strcmp(ix->name[mid], name);
    if (c == 0) {
      while (mid > 0 && strcmp(ix->name[mid - 1], name) == 0) --mid;
      return ix->index[mid];
    }
    if (c < 0) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

void sc_names_free(scNameIndex *ix) {
  free(ix->name);
  free(ix->index);
  memset(ix, 0, sizeof *ix);
}
