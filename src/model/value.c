// Attribute values: numbers, vectors, poses, axes, choices, and the checks
// that an element has only known attributes and children (see loader.h).
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "loader.h"
#include "sidcar/pose.h"

// A value for a message: at most 40 characters, control characters
// escaped, "..." when cut.
static const char *shown(const char *s, char buf[64]) {
  size_t o = 0;
  for (size_t i = 0; s[i]; ++i) {
    if (o > 40) {
      memcpy(buf + o, "...", 4);
      return buf;
    }
    unsigned char c = (unsigned char)s[i];
    if (c == '\t' || c == '\n' || c == '\r') {
      buf[o++] = '\\';
      buf[o++] = c == '\t' ? 't' : c == '\n' ? 'n' : 'r';
    } else {
      buf[o++] = (char)c;
    }
  }
  buf[o] = 0;
  return buf;
}

static bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' ||
         c == '\v';
}

bool sc_parse_number(const char *s, scNumSyntax syntax, double *out,
                     const char **why) {
  *why = "is not a number";
  const char *p = s;
  while (is_blank(*p)) ++p;
  const char *start = p;
  if (*p == '+' || *p == '-') ++p;
  int digits = 0;
  while (isdigit((unsigned char)*p)) ++p, ++digits;
  if (*p == '.') {
    ++p;
    while (isdigit((unsigned char)*p)) ++p, ++digits;
  }
  if (digits == 0) return false;
  if (*p == 'e' || *p == 'E') {
    const char *q = p + 1;
    if (*q == '+' || *q == '-') ++q;
    if (!isdigit((unsigned char)*q)) return false;
    while (isdigit((unsigned char)*q)) ++q;
    p = q;
  }
  const char *end = p;
  if (syntax == SC_SYNTAX_SIDCAR)
    while (is_blank(*p)) ++p;
  if (*p) {
    if (syntax == SC_SYNTAX_URDF && is_blank(*p))
      *why = "is not a number (urdfdom takes no blanks after it)";
    return false;
  }
  char buf[128];
  size_t n = (size_t)(end - start);
  if (n >= sizeof buf) {
    char *big = malloc(n + 1);
    if (!big) return false;
    memcpy(big, start, n);
    big[n] = 0;
    *out = strtod(big, NULL);
    free(big);
  } else {
    memcpy(buf, start, n);
    buf[n] = 0;
    *out = strtod(buf, NULL);
  }
  if (!isfinite(*out)) {
    *why = "is not a finite number";
    return false;
  }
  return true;
}

bool sc_ld_number(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, bool required, double *out) {
  const char *v = sc_xml_attr(e, attr);
  if (!v) {
    if (!required) return true;
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  }
  const char *why;
  double x;
  if (!sc_parse_number(v, ld->syntax, &x, &why)) {
    char buf[64];
    return sc_ld_error(ld, e->line, "%s: '%s': '%s' %s", ctx, attr,
                       shown(v, buf), why);
  }
  *out = x;
  return true;
}

// Splits text into numbers: URDF syntax splits at spaces only (as
// urdfdom); the sidcar syntax at any blank. Returns the count, or -1 with
// the bad token in tok (and *why).
static int split_numbers(const char *text, scNumSyntax syntax, double *out,
                         int cap, char tok[64], const char **why) {
  int n = 0;
  const char *p = text;
  for (;;) {
    while (*p == ' ' || (syntax == SC_SYNTAX_SIDCAR && is_blank(*p))) ++p;
    if (!*p) return n;
    const char *q = p;
    while (*q && *q != ' ' && !(syntax == SC_SYNTAX_SIDCAR && is_blank(*q)))
      ++q;
    size_t len = (size_t)(q - p);
    char small[64];
    char *piece = len < sizeof small ? small : malloc(len + 1);
    if (!piece) {
      *why = "cannot be read (out of memory)";
      tok[0] = 0;
      return -1;
    }
    memcpy(piece, p, len);
    piece[len] = 0;
    double x;
    bool ok = sc_parse_number(piece, syntax, &x, why);
    if (!ok) {
      bool has_blank = false;
      for (size_t i = 0; i < len; ++i) has_blank |= is_blank(piece[i]);
      if (has_blank)
        *why = "is not a number (separate numbers with spaces: urdfdom "
               "takes no tabs or line breaks here)";
      shown(piece, tok);
    }
    if (piece != small) free(piece);
    if (!ok) return -1;
    if (n < cap) out[n] = x;
    ++n;
    p = q;
  }
}

bool sc_ld_vector(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, int n, bool required, double *out) {
  const char *v = sc_xml_attr(e, attr);
  if (!v) {
    if (!required) return true;
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  }
  double tmp[8];
  char tok[64];
  const char *why;
  int got = split_numbers(v, ld->syntax, tmp, 8, tok, &why);
  if (got < 0)
    return sc_ld_error(ld, e->line, "%s: '%s': '%s' %s", ctx, attr, tok, why);
  if (got != n) {
    char buf[64];
    return sc_ld_error(ld, e->line, "%s: '%s': expected %d numbers, got %d "
                       "('%s')", ctx, attr, n, got, shown(v, buf));
  }
  memcpy(out, tmp, (size_t)n * sizeof *out);
  return true;
}

bool sc_ld_number_list(scLoader *ld, const scXmlElem *e, const char *ctx,
                       const char *what, const char *text, double **out,
                       int *count) {
  char tok[64];
  const char *why;
  int n = split_numbers(text ? text : "", ld->syntax, NULL, 0, tok, &why);
  if (n < 0)
    return sc_ld_error(ld, e->line, "%s: %s: '%s' %s", ctx, what, tok, why);
  if (n == 0)
    return sc_ld_error(ld, e->line, "%s: %s: no numbers", ctx, what);
  double *v = malloc((size_t)n * sizeof *v);
  if (!v) return sc_ld_oom(ld);
  split_numbers(text, ld->syntax, v, n, tok, &why);
  *out = v;
  *count = n;
  return true;
}

bool sc_ld_origin(scLoader *ld, const scXmlElem *origin, const char *ctx,
                  scPose *out) {
  *out = sc_pose_identity();
  if (!origin) return true;
  char sub[256];
  snprintf(sub, sizeof sub, "%s: <origin>", ctx);
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
  if (!sc_ld_vector(ld, origin, sub, "xyz", 3, false, xyz) ||
      !sc_ld_vector(ld, origin, sub, "rpy", 3, false, rpy))
    return false;
  memcpy(out->p, xyz, sizeof xyz);
  sc_quat_from_rpy(rpy[0], rpy[1], rpy[2], out->q);
  return true;
}

bool sc_ld_axis(scLoader *ld, const scXmlElem *e, const char *ctx,
                const char *attr, bool required, double out[3]) {
  double v[3] = {0.0, 0.0, 0.0};
  if (!sc_xml_attr(e, attr)) {
    if (!required) return true;
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  }
  if (!sc_ld_vector(ld, e, ctx, attr, 3, true, v)) return false;
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 1e-12) || !isfinite(n))
    return sc_ld_error(ld, e->line, "%s: '%s': the axis (%g %g %g) has no "
                       "direction (length 0)", ctx, attr, v[0], v[1], v[2]);
  for (int i = 0; i < 3; ++i) out[i] = v[i] / n;
  return true;
}

bool sc_ld_choice(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, const char *const *choices, bool required,
                  int *out) {
  const char *v = sc_xml_attr(e, attr);
  if (!v) {
    if (!required) return true;
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  }
  for (int i = 0; choices[i]; ++i) {
    if (strcmp(v, choices[i]) == 0) {
      *out = i;
      return true;
    }
  }
  char list[256] = "";
  for (int i = 0; choices[i]; ++i) {
    size_t used = strlen(list);
    snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "",
             choices[i]);
  }
  char buf[64];
  return sc_ld_error(ld, e->line, "%s: '%s': '%s' is not one of %s", ctx,
                     attr, shown(v, buf), list);
}

static bool in_list(const char *name, const char *const *list, bool *once) {
  for (int i = 0; list && list[i]; ++i) {
    size_t n = strlen(list[i]);
    bool q = n > 0 && list[i][n - 1] == '?';
    if (q) --n;
    if (strlen(name) == n && strncmp(name, list[i], n) == 0) {
      if (once) *once = q;
      return true;
    }
  }
  return false;
}

static void list_names(char *out, size_t cap, const char *const *a,
                       const char *const *b) {
  out[0] = 0;
  const char *const *lists[2] = {a, b};
  for (int l = 0; l < 2; ++l) {
    for (int i = 0; lists[l] && lists[l][i]; ++i) {
      size_t used = strlen(out), n = strlen(lists[l][i]);
      if (n && lists[l][i][n - 1] == '?') --n;
      snprintf(out + used, cap - used, "%s%.*s", used ? ", " : "", (int)n,
               lists[l][i]);
    }
  }
}

bool sc_ld_known_attrs(scLoader *ld, const scXmlElem *e, const char *ctx,
                       const char *const *allowed, const char *const *more) {
  for (int i = 0; i < e->nattr; ++i) {
    const char *a = e->attr[i].name;
    if (in_list(a, allowed, NULL) || in_list(a, more, NULL)) continue;
    char list[400];
    list_names(list, sizeof list, allowed, more);
    char buf[64];
    return sc_ld_error(ld, e->line, "%s: unknown attribute '%s' (known: %s)",
                       ctx, shown(a, buf), list[0] ? list : "none");
  }
  return true;
}

bool sc_ld_known_children(scLoader *ld, const scXmlElem *e, const char *ctx,
                          const char *const *allowed) {
  for (int i = 0; i < e->nchild; ++i) {
    const scXmlElem *c = e->child[i];
    bool once = false;
    char buf[64];
    if (!in_list(c->name, allowed, &once)) {
      char list[400];
      list_names(list, sizeof list, allowed, NULL);
      return sc_ld_error(ld, c->line, "%s: unknown element <%s> (known: %s)",
                         ctx, shown(c->name, buf), list[0] ? list : "none");
    }
    if (once && sc_xml_next(e, c, c->name))
      return sc_ld_error(ld, sc_xml_next(e, c, c->name)->line,
                         "%s: more than one <%s>", ctx, shown(c->name, buf));
  }
  return true;
}
