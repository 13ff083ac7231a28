// Numeric column files: "t,x" histories and "x,f" curves.
#include "sidcar/table_file.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { kMaxCols = 16 };

// Splits a line (comment already cut) into fields at commas and/or runs of
// whitespace. Returns the field count, or -1 for an empty field ("1,,2").
static int split_fields(char *s, char **field, int max_fields) {
  int n = 0;
  char *p = s;
  while (isspace((unsigned char)*p)) ++p;
  if (*p == 0) return 0;
  for (;;) {
    if (*p == ',') return -1; // nothing before this comma
    if (n == max_fields) return max_fields + 1;
    field[n++] = p;
    while (*p && *p != ',' && !isspace((unsigned char)*p)) ++p;
    char *end = p;
    while (isspace((unsigned char)*p)) ++p;
    bool comma = (*p == ',');
    if (comma) {
      ++p;
      while (isspace((unsigned char)*p)) ++p;
      if (*p == 0) return -1; // trailing comma: an empty last field
    }
    *end = 0;
    if (*p == 0) return n;
  }
}

static bool parse_number(const char *s, double *out) {
  errno = 0;
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end != 0) return false;
  *out = v;
  return true;
}

// A header line has no numeric field: "t[s],x[m]". A data row with a typo
// ("O,0") is then reported, not silently taken for a header.
static bool any_numeric(char **field, int n) {
  double v;
  for (int i = 0; i < n; ++i)
    if (parse_number(field[i], &v)) return true;
  return false;
}

bool sc_table_read(const char *path, size_t cols, const char *const *names,
                   bool increasing_first, size_t min_rows, scTable *out,
                   scError *err) {
  memset(out, 0, sizeof *out);
  out->cols = cols;
  if (cols == 0 || cols > kMaxCols) {
    sc_error_set(err, "%s: internal: bad column count %zu", path, cols);
    return false;
  }
  FILE *fp = fopen(path, "r");
  if (!fp) {
    sc_error_set(err, "%s: cannot open: %s", path, strerror(errno));
    return false;
  }
  char *buf = NULL;
  size_t cap = 0, rows_cap = 0, lineno = 0;
  bool header_allowed = true, ok = true;
  ssize_t len;
  while ((len = getline(&buf, &cap, fp)) >= 0) {
    ++lineno;
    if ((size_t)len != strlen(buf)) {
      sc_error_set(err, "%s:%zu: contains a NUL byte (not a text file?)",
                   path, lineno);
      ok = false;
      break;
    }
    if (lineno == 1 && (unsigned char)buf[0] == 0xEF &&
        (unsigned char)buf[1] == 0xBB && (unsigned char)buf[2] == 0xBF) {
      sc_error_set(err, "%s:1: the file starts with a UTF-8 byte-order "
                        "mark: save the file without it", path);
      ok = false;
      break;
    }
    char *hash = strchr(buf, '#');
    if (hash) *hash = 0;
    if (strchr(buf, ';')) {
      // a spreadsheet's export in a locale with decimal commas
      sc_error_set(err, "%s:%zu: ';' is not a column separator: use commas "
                        "or spaces (and a decimal point)", path, lineno);
      ok = false;
      break;
    }
    char *field[kMaxCols + 1];
    int n = split_fields(buf, field, kMaxCols);
    if (n == 0) continue;
    if (n < 0) {
      sc_error_set(err, "%s:%zu: empty field", path, lineno);
      ok = false;
      break;
    }
    if (header_allowed && !any_numeric(field, n)) {
      header_allowed = false; // the first non-blank line may be a header
      continue;
    }
    header_allowed = false;
    if ((size_t)n != cols) {
      sc_error_set(err, "%s:%zu: expected %zu columns (", path, lineno, cols);
      for (size_t c = 0; c < cols; ++c) {
        size_t used = strlen(err->message);
        snprintf(err->message + used, sizeof err->message - used, "%s%s",
                 c ? ", " : "", names[c]);
      }
      size_t used = strlen(err->message);
      snprintf(err->message + used, sizeof err->message - used,
               "), found %d", n > kMaxCols ? kMaxCols + 1 : n);
      ok = false;
      break;
    }
    if (out->rows == rows_cap) {
      size_t nc = rows_cap ? 2 * rows_cap : 1024;
      double *nv = realloc(out->value, nc * cols * sizeof *nv);
      if (nv) out->value = nv;
      size_t *nl = nv ? realloc(out->line, nc * sizeof *nl) : NULL;
      if (!nv || !nl) {
        sc_error_set(err, "%s:%zu: out of memory", path, lineno);
        ok = false;
        break;
      }
      out->line = nl;
      rows_cap = nc;
    }
    double *row = out->value + out->rows * cols;
    for (size_t c = 0; c < cols && ok; ++c) {
      if (!parse_number(field[c], &row[c])) {
        sc_error_set(err, "%s:%zu: %s: '%.40s' is not a number", path,
                     lineno, names[c], field[c]);
        ok = false;
      } else if (!isfinite(row[c])) {
        sc_error_set(err, "%s:%zu: %s: '%.40s' is not a finite number",
                     path, lineno, names[c], field[c]);
        ok = false;
      }
    }
    if (!ok) break;
    if (increasing_first && out->rows > 0) {
      double prev = out->value[(out->rows - 1) * cols];
      if (!(row[0] > prev)) {
        sc_error_set(err,
                     "%s:%zu: %s = %.17g is not greater than %.17g on line "
                     "%zu (rows must be in increasing %s order)",
                     path, lineno, names[0], row[0], prev,
                     out->line[out->rows - 1], names[0]);
        ok = false;
        break;
      }
    }
    out->line[out->rows++] = lineno;
  }
  if (ok && ferror(fp)) {
    sc_error_set(err, "%s: read error: %s", path, strerror(errno));
    ok = false;
  }
  free(buf);
  fclose(fp);
  if (ok && out->rows < min_rows) {
    if (out->rows == 0)
      sc_error_set(err, "%s: no data rows", path);
    else
      sc_error_set(err, "%s: needs at least %zu data rows, found %zu", path,
                   min_rows, out->rows);
    ok = false;
  }
  if (!ok) sc_table_free(out);
  return ok;
}

void sc_table_free(scTable *t) {
  free(t->value);
  free(t->line);
  t->value = NULL;
  t->line = NULL;
  t->rows = 0;
}

void sc_table_column(const scTable *t, size_t c, double *dst) {
  for (size_t r = 0; r < t->rows; ++r) dst[r] = t->value[r * t->cols + c];
}
