// Scenario files: YAML time tables of commands, parsed with libyaml.
#include "sidcar/scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <yaml.h>

// The document as a compact tree, built from libyaml's events (its own
// document loader takes about 25 times the file in memory; this about 2):
// nodes in one array, a collection's children contiguous in `kid` (a
// mapping's as key, value, key, value), scalars' text in one arena.
typedef enum NodeType { SCALAR, SEQUENCE, MAPPING } NodeType;
typedef struct Node {  // 12 bytes: a large table is millions of them
  unsigned type : 2;   // NodeType
  unsigned plain : 1;  // a scalar written plain (not quoted)
  unsigned line : 29;  // where it starts, 1-based (a file's lines are
                       // fewer: 256 MiB at most)
  uint32_t a, b;       // scalar: text offset; collection: first kid, count
} Node;
typedef struct Doc {
  Node *node;
  size_t nnode, cap_node;
  uint32_t *kid;
  size_t nkid, cap_kid;
  char *text;
  size_t ntext, cap_text;
  uint32_t root;       // UINT32_MAX: no node
} Doc;
typedef const Node CNode; // what the parser below reads

typedef struct Ctx {
  const char *path;
  const Doc *doc;
  scError *err;
  int lines; // the file's: an empty node at its end is put on the last
} Ctx;

static int line_of(const CNode *n) { return (int)n->line; }

static bool fail(Ctx *c, const CNode *n, const char *what) {
  int line = n ? line_of(n) : 1;
  sc_error_set(c->err, "%s:%d: %s", c->path, line > c->lines ? c->lines : line,
               what);
  return false;
}

static const char *text_of(const Doc *d, const Node *n) {
  return d->text + n->a;
}

static const char *scalar_in(const Doc *d, const CNode *n) {
  return n && n->type == SCALAR ? text_of(d, n) : NULL;
}
#define scalar(n) scalar_in(c->doc, (n))

// Child i of a collection (a mapping's key k is 2k, its value 2k + 1).
static const Node *kid(const Doc *d, const Node *n, size_t i) {
  return &d->node[d->kid[n->a + i]];
}

// Text of the file fit for a one-line message: at most 40 bytes, a
// control character (a quoted "\n") shown as '?'.
typedef struct Shown { char s[48]; } Shown;
static Shown shown(const char *text) {
  Shown o;
  size_t n = 0;
  for (; text && text[n] && n < 40; ++n) {
    unsigned char ch = (unsigned char)text[n];
    o.s[n] = ch < 0x20 || ch == 0x7f ? '?' : (char)ch;
  }
  if (text && text[n]) o.s[n++] = '~'; // cut
  o.s[n] = 0;
  return o;
}

static bool has_control(const char *text) {
  for (const unsigned char *p = (const unsigned char *)text; *p; ++p)
    if (*p < 0x20 || *p == 0x7f) return true;
  return false;
}

static const char *node_kind_in(const Doc *d, const CNode *n) {
  return !n ? "nothing"
         : n->type == SEQUENCE   ? "a list"
         : n->type == MAPPING    ? "a mapping"
         : !*text_of(d, n)       ? "nothing (an empty value)"
                                 : "text";
}
#define node_kind(n) node_kind_in(c->doc, (n))

// A decimal number as written by people: [+-]digits[.digits][e[+-]digits]
// (either side of the point may be empty, not both). Not YAML 1.1's
// 0x1f, 0o17, 1_000 or strtod's hex floats, nan and inf.
static bool decimal(const char *s) {
  const char *p = s;
  bool digits = false;
  if (*p == '+' || *p == '-') ++p;
  while (isdigit((unsigned char)*p)) ++p, digits = true;
  if (*p == '.') {
    ++p;
    while (isdigit((unsigned char)*p)) ++p, digits = true;
  }
  if (!digits) return false;
  if (*p == 'e' || *p == 'E') {
    ++p;
    if (*p == '+' || *p == '-') ++p;
    if (!isdigit((unsigned char)*p)) return false;
    while (isdigit((unsigned char)*p)) ++p;
  }
  return *p == 0;
}

// YAML's and C's spellings of NaN and infinity: .nan, .inf, -.Inf, nan,
// inf, infinity.
static bool non_finite_word(const char *s) {
  if (*s == '+' || *s == '-') ++s;
  if (*s == '.') ++s;
  char w[10];
  size_t n = 0;
  for (; s[n] && n + 1 < sizeof w; ++n) w[n] = (char)tolower((unsigned char)s[n]);
  if (s[n]) return false;
  w[n] = 0;
  return strcmp(w, "nan") == 0 || strcmp(w, "inf") == 0 ||
         strcmp(w, "infinity") == 0;
}

static bool number(Ctx *c, const CNode *n, const char *what,
                   double *out) {
  const char *s = scalar(n);
  char msg[256];
  if (!s) {
    snprintf(msg, sizeof msg, "%s must be a number, not %s", what,
             node_kind(n));
    return fail(c, n, msg);
  }
  if (!*s) {
    snprintf(msg, sizeof msg, "%s has no value (a number goes here)", what);
    return fail(c, n, msg);
  }
  if (non_finite_word(s)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a finite number", what,
             shown(s).s);
    return fail(c, n, msg);
  }
  if (!decimal(s)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a number (a decimal such "
             "as 0.5 or 1e-4)", what, shown(s).s);
    return fail(c, n, msg);
  }
  double v = strtod(s, NULL);
  if (!isfinite(v)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a finite number (beyond "
             "1.8e308)", what, shown(s).s);
    return fail(c, n, msg);
  }
  *out = v;
  return true;
}

static bool parse_points(Ctx *c, const CNode *seq, scScenarioInput *in) {
  if (seq->type != SEQUENCE)
    return fail(c, seq, "points must be a list of [t, value] pairs");
  size_t n = seq->b;
  if (n == 0) return fail(c, seq, "an input needs at least one point");
  in->t = malloc(n * sizeof *in->t);
  in->v = malloc(n * sizeof *in->v);
  if (!in->t || !in->v) return fail(c, seq, "out of memory");
  for (size_t i = 0; i < n; ++i) {
    CNode *pt = kid(c->doc, seq, i);
    if (pt->type != SEQUENCE || pt->b != 2)
      return fail(c, pt, "a point must be [t, value] (two numbers in "
                         "brackets)");
    CNode *tn = kid(c->doc, pt, 0), *vn = kid(c->doc, pt, 1);
    if (!number(c, tn, "t", &in->t[i]) || !number(c, vn, "value", &in->v[i]))
      return false;
    if (i > 0 && !(in->t[i] > in->t[i - 1])) {
      char msg[200];
      snprintf(msg, sizeof msg, "input '%s': t = %g is not after %g (points "
               "must be in increasing time order)", shown(in->name).s,
               in->t[i], in->t[i - 1]);
      return fail(c, tn, msg);
    }
    in->n = i + 1;
  }
  return true;
}

static bool parse_input(Ctx *c, const char *name, const CNode *key,
                        const CNode *val, scScenarioInput *in) {
  in->name = strdup(name);
  in->line = line_of(key);
  in->interp = SC_INTERP_LINEAR;
  if (!in->name) return fail(c, key, "out of memory");
  if (val->type == SEQUENCE) return parse_points(c, val, in);
  if (val->type != MAPPING) {
    char msg[200];
    snprintf(msg, sizeof msg, "input '%s': an input is a list of [t, value] "
             "points or a mapping {interp, points}, not %s", shown(name).s,
             node_kind(val));
    return fail(c, val, msg);
  }
  const CNode *points = NULL;
  for (size_t p = 0; p < val->b; ++p) {
    CNode *k = kid(c->doc, val, 2 * p), *v = kid(c->doc, val, 2 * p + 1);
    const char *ks = scalar(k);
    if (ks && strcmp(ks, "points") == 0) {
      points = v;
    } else if (ks && strcmp(ks, "interp") == 0) {
      const char *vs = scalar(v);
      if (vs && strcmp(vs, "linear") == 0) in->interp = SC_INTERP_LINEAR;
      else if (vs && strcmp(vs, "step") == 0) in->interp = SC_INTERP_STEP;
      else return fail(c, v, "interp must be linear or step");
    } else {
      char msg[200];
      if (!ks) return fail(c, k, "a key must be text, not a list or mapping");
      snprintf(msg, sizeof msg, "input '%s': unknown key '%s' (expected "
               "interp, points)", shown(name).s, shown(ks).s);
      return fail(c, k, msg);
    }
  }
  if (!points) return fail(c, val, "input needs points: [[t, value], ...]");
  return parse_points(c, points, in);
}

static bool parse_root(Ctx *c, scScenario *s) {
  CNode *root =
      c->doc->root == UINT32_MAX ? NULL : &c->doc->node[c->doc->root];
  if (!root || (root->type == SCALAR && !*scalar(root) && root->plain)) {
    sc_error_set(c->err, "%s:1: empty scenario: no duration, dt, slope or "
                 "inputs (an empty file, or nothing but comments)", c->path);
    return false;
  }
  if (root->type != MAPPING)
    return fail(c, root, "a scenario is a mapping (duration, dt, slope, "
                         "inputs)");
  for (size_t p = 0; p < root->b; ++p) {
    CNode *k = kid(c->doc, root, 2 * p);
    CNode *v = kid(c->doc, root, 2 * p + 1);
    const char *ks = scalar(k);
    if (!ks) return fail(c, k, "a key must be text, not a list or mapping");
    if (strcmp(ks, "duration") == 0) {
      if (!number(c, v, "duration", &s->duration)) return false;
      if (!(s->duration > 0.0)) return fail(c, v, "duration must be > 0");
      s->duration_line = line_of(v);
    } else if (strcmp(ks, "dt") == 0) {
      if (!number(c, v, "dt", &s->dt)) return false;
      if (!(s->dt > 0.0)) return fail(c, v, "dt must be > 0");
      s->dt_line = line_of(v);
    } else if (strcmp(ks, "slope") == 0) {
      // Road grade [%]: a scenario of a hill start carries its hill.
      if (!number(c, v, "slope", &s->slope_pct)) return false;
      if (!(fabs(s->slope_pct) <= 100.0))
        return fail(c, v, "slope must be within -100..100 % (45 degrees)");
      s->has_slope = true;
    } else if (strcmp(ks, "inputs") == 0) {
      if (v->type != MAPPING) {
        char msg[200];
        snprintf(msg, sizeof msg, "inputs must be a mapping of input names "
                 "to tables, not %s", node_kind(v));
        return fail(c, v, msg);
      }
      size_t n = v->b;
      s->input = calloc(n + 1, sizeof *s->input);
      if (!s->input) return fail(c, v, "out of memory");
      for (size_t q = 0; q < n; ++q) {
        CNode *ik = kid(c->doc, v, 2 * q);
        CNode *iv = kid(c->doc, v, 2 * q + 1);
        const char *name = scalar(ik);
        if (!name || !*name) return fail(c, ik, "an input name must be text");
        if (has_control(name)) {
          char msg[200];
          snprintf(msg, sizeof msg, "input name '%s' has a control "
                   "character", shown(name).s);
          return fail(c, ik, msg);
        }
        if (sc_scenario_find(s, name)) {
          char msg[200];
          snprintf(msg, sizeof msg, "input '%s' is given twice",
                   shown(name).s);
          return fail(c, ik, msg);
        }
        if (!parse_input(c, name, ik, iv, &s->input[s->ninput++]))
          return false;
      }
    } else {
      char msg[200];
      snprintf(msg, sizeof msg, "unknown key '%s' (expected duration, dt, "
               "slope, inputs)", shown(ks).s);
      return fail(c, k, msg);
    }
  }
  return true;
}

// Limits of the YAML reader: a scenario nests 4 deep (root, inputs, an
// input, its points, a point); libyaml's document loader is quadratic in
// the depth and hangs on `[[[[...` 200k deep, so the depth is checked on
// the events before any document is built.
enum { kYamlMaxDepth = 16 };
#define SC_YAML_MAX_BYTES ((size_t)256 << 20) // 256 MiB

// The length of the YAML line break at buf[i] (0: none), as libyaml
// counts lines: CR LF, CR, LF, NEL (U+0085), LS and PS (U+2028, U+2029).
static size_t line_break(const unsigned char *buf, size_t size, size_t i) {
  if (buf[i] == '\r') return i + 1 < size && buf[i + 1] == '\n' ? 2 : 1;
  if (buf[i] == '\n') return 1;
  if (buf[i] == 0xC2 && i + 1 < size && buf[i + 1] == 0x85) return 2;
  if (buf[i] == 0xE2 && i + 2 < size && buf[i + 1] == 0x80 &&
      (buf[i + 2] == 0xA8 || buf[i + 2] == 0xA9))
    return 3;
  return 0;
}

// The line of byte `at` (1-based); at == size: the number of lines (a
// final line break does not start another).
static size_t line_at(const unsigned char *buf, size_t size, size_t at) {
  size_t line = 1;
  for (size_t i = 0; i < at && i < size;) {
    size_t n = line_break(buf, size, i);
    i += n ? n : 1;
    if (n && (i < size || at < size)) ++line;
  }
  return line;
}

// libyaml's message at its line. A reader error (bad UTF-8, a control
// character) carries a byte offset, not a mark: its line is counted here.
static void yaml_fail(const char *path, const yaml_parser_t *p,
                      const unsigned char *buf, size_t size, scError *err) {
  size_t line = p->problem_mark.line + 1;
  if (p->error == YAML_READER_ERROR)
    line = line_at(buf, size, p->problem_offset);
  // At the end of the stream libyaml's mark is past the last line: a
  // truncated file is reported at its last line.
  size_t lines = line_at(buf, size, size);
  if (line > lines) line = lines;
  const char *what = p->problem ? p->problem : "syntax error";
  // A tab where YAML takes spaces (indentation): libyaml says "found
  // character that cannot start any token".
  size_t at = p->problem_mark.index;
  if (p->error == YAML_SCANNER_ERROR && at < size && buf[at] == '\t')
    what = "a tab: YAML indents with spaces, never tabs";
  sc_error_set(err, "%s:%zu: YAML: %s", path, line, what);
}

// What libyaml would take but a scenario does not: a byte-order mark (an
// editor's; YAML allows it, the table files do not, and a UTF-16 one
// would make libyaml read UTF-16) and a NUL byte (a binary file).
static bool check_bytes(const char *path, const unsigned char *buf,
                        size_t size, scError *err) {
  if (size >= 3 && buf[0] == 0xEF && buf[1] == 0xBB && buf[2] == 0xBF) {
    sc_error_set(err, "%s:1: the file starts with a UTF-8 byte-order mark: "
                      "save the file without it", path);
    return false;
  }
  if (size >= 2 && ((buf[0] == 0xFF && buf[1] == 0xFE) ||
                    (buf[0] == 0xFE && buf[1] == 0xFF))) {
    sc_error_set(err, "%s:1: the file starts with a UTF-16 byte-order mark: "
                      "save it as UTF-8 without it", path);
    return false;
  }
  const unsigned char *nul = memchr(buf, 0, size);
  if (nul) {
    size_t line = line_at(buf, size, (size_t)(nul - buf));
    sc_error_set(err, "%s:%zu: contains a NUL byte (not a text file?)", path,
                 line);
    return false;
  }
  return true;
}

// The whole file, at most SC_YAML_MAX_BYTES.
static unsigned char *read_all(const char *path, size_t *size, scError *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    sc_error_set(err, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  size_t cap = 0, n = 0;
  unsigned char *buf = NULL;
  const char *why = NULL;
  for (;;) {
    if (n == cap) {
      if (cap >= SC_YAML_MAX_BYTES) {
        why = "too large";
        break;
      }
      size_t next = cap ? cap * 2 : (size_t)1 << 16;
      unsigned char *more = realloc(buf, next);
      if (!more) {
        why = "out of memory";
        break;
      }
      buf = more;
      cap = next;
    }
    size_t got = fread(buf + n, 1, cap - n, fp);
    n += got;
    if (got > 0) continue;
    if (ferror(fp)) why = "read error";
    break;
  }
  int saved = errno;
  fclose(fp);
  if (!why) {
    *size = n;
    return buf;
  }
  free(buf);
  if (strcmp(why, "too large") == 0)
    sc_error_set(err, "%s: larger than %zu MiB, the limit of a YAML input",
                 path, SC_YAML_MAX_BYTES >> 20);
  else if (strcmp(why, "read error") == 0)
    sc_error_set(err, "%s: cannot read: %s", path, strerror(saved));
  else
    sc_error_set(err, "%s: out of memory", path);
  return NULL;
}

static void doc_free(Doc *d) {
  free(d->node);
  free(d->kid);
  free(d->text);
  memset(d, 0, sizeof *d);
}

// Room for `more` items in a growable array (doubling); false: no memory.
static bool grow(void **arr, size_t *cap, size_t need, size_t size) {
  if (need <= *cap) return true;
  size_t next = *cap ? *cap : 1024;
  while (next < need) next *= 2;
  void *p = realloc(*arr, next * size);
  if (!p) return false;
  *arr = p;
  *cap = next;
  return true;
}

// A new node of `type` at `line`; its index, or UINT32_MAX without memory.
static uint32_t add_node(Doc *d, NodeType type, int line) {
  if (d->nnode >= UINT32_MAX - 1 ||
      !grow((void **)&d->node, &d->cap_node, d->nnode + 1, sizeof *d->node))
    return UINT32_MAX;
  Node *n = &d->node[d->nnode];
  memset(n, 0, sizeof *n);
  n->type = (unsigned)type & 3u;
  n->line = (unsigned)line & 0x1fffffffu;
  return (uint32_t)d->nnode++;
}

// The events, as they come: one document, no aliases, nesting at most
// kYamlMaxDepth, and the tree built. Linear in the file. `open` holds the
// collections being read and `done` the finished children not yet given
// to their collection (a collection's are the top of it when it ends).
static bool build_doc(const char *path, const unsigned char *buf, size_t size,
                      Doc *d, scError *err) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) {
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  yaml_parser_set_input_string(&p, buf, size);
  d->root = UINT32_MAX;
  uint32_t open[kYamlMaxDepth + 1];
  size_t open_done[kYamlMaxDepth + 1]; // `done`'s height when each opened
  uint32_t *done = NULL;
  size_t ndone = 0, cap_done = 0;
  int depth = 0, docs = 0;
  bool ok = true, finished = false, oom = false;
  while (ok && !finished) {
    yaml_event_t e;
    if (!yaml_parser_parse(&p, &e)) {
      yaml_fail(path, &p, buf, size, err);
      ok = false;
      break;
    }
    size_t line = e.start_mark.line + 1;
    uint32_t made = UINT32_MAX; // a node finished by this event
    switch (e.type) {
    case YAML_DOCUMENT_START_EVENT:
      if (++docs > 1) {
        sc_error_set(err, "%s:%zu: a second YAML document: a scenario is "
                          "one document", path, line);
        ok = false;
      }
      break;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT:
      if (depth + 1 > kYamlMaxDepth) {
        sc_error_set(err, "%s:%zu: YAML nested deeper than %d levels", path,
                     line, kYamlMaxDepth);
        ok = false;
        break;
      }
      open[depth] = add_node(d, e.type == YAML_SEQUENCE_START_EVENT ? SEQUENCE
                                                                    : MAPPING,
                             (int)line);
      open_done[depth++] = ndone;
      if (open[depth - 1] == UINT32_MAX) oom = true;
      break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: {
      uint32_t id = open[--depth];
      size_t from = open_done[depth], n = ndone - from;
      if (!grow((void **)&d->kid, &d->cap_kid, d->nkid + n, sizeof *d->kid)) {
        oom = true;
        break;
      }
      if (n) memcpy(d->kid + d->nkid, done + from, n * sizeof *done);
      d->node[id].a = (uint32_t)d->nkid;
      d->node[id].b = (uint32_t)(d->node[id].type == MAPPING ? n / 2 : n);
      d->nkid += n;
      ndone = from;
      made = id;
      break;
    }
    case YAML_SCALAR_EVENT: {
      size_t len = e.data.scalar.length;
      made = add_node(d, SCALAR, (int)line);
      if (made == UINT32_MAX || d->ntext + len + 1 > UINT32_MAX ||
          !grow((void **)&d->text, &d->cap_text, d->ntext + len + 1, 1)) {
        oom = true;
        break;
      }
      memcpy(d->text + d->ntext, e.data.scalar.value, len);
      d->text[d->ntext + len] = '\0';
      d->node[made].a = (uint32_t)d->ntext;
      d->node[made].plain = e.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
      d->ntext += len + 1;
      break;
    }
    case YAML_ALIAS_EVENT:
      sc_error_set(err, "%s:%zu: YAML aliases (*name) are not supported in "
                        "a scenario", path, line);
      ok = false;
      break;
    case YAML_STREAM_END_EVENT: finished = true; break;
    default: break;
    }
    if (made != UINT32_MAX && ok && !oom) {
      if (depth == 0) {
        d->root = made;
      } else if (!grow((void **)&done, &cap_done, ndone + 1, sizeof *done)) {
        oom = true;
      } else {
        done[ndone++] = made;
      }
    }
    if (oom && ok) {
      sc_error_set(err, "%s: out of memory", path);
      ok = false;
    }
    yaml_event_delete(&e);
  }
  free(done);
  yaml_parser_delete(&p);
  return ok;
}

typedef struct Key {
  const char *text;
  int line;
} Key;

static int cmp_key(const void *a, const void *b) {
  const Key *x = a, *y = b;
  int c = strcmp(x->text, y->text);
  if (c) return c;
  return (x->line > y->line) - (x->line < y->line);
}

// No mapping of the document gives a key twice (libyaml keeps both; the
// last would win silently). Every node once: n log n.
static bool check_duplicates(const char *path, const Doc *d, int lines,
                             scError *err) {
  for (size_t i = 0; i < d->nnode; ++i) {
    const Node *n = &d->node[i];
    if (n->type != MAPPING || n->b < 2) continue;
    Key *keys = malloc(n->b * sizeof *keys);
    if (!keys) {
      sc_error_set(err, "%s: out of memory", path);
      return false;
    }
    size_t m = 0;
    for (size_t q = 0; q < n->b; ++q) {
      const Node *k = kid(d, n, 2 * q);
      if (k->type == SCALAR) keys[m++] = (Key){text_of(d, k), (int)k->line};
    }
    qsort(keys, m, sizeof *keys, cmp_key);
    for (size_t j = 1; j < m; ++j) {
      if (strcmp(keys[j - 1].text, keys[j].text) != 0) continue;
      int at = keys[j].line, first = keys[j - 1].line;
      sc_error_set(err, "%s:%d: key '%s' is given twice (first at line "
                        "%d)", path, at > lines ? lines : at,
                   shown(keys[j].text).s, first > lines ? lines : first);
      free(keys);
      return false;
    }
    free(keys);
  }
  return true;
}

scScenario *sc_scenario_load(const char *path, scError *err) {
  size_t size = 0;
  unsigned char *buf = read_all(path, &size, err);
  if (!buf) return NULL;
  scScenario *s = sc_scenario_load_string((const char *)buf, size, path, err);
  free(buf);
  return s;
}

scScenario *sc_scenario_load_string(const char *text, size_t size,
                                    const char *path, scError *err) {
  const unsigned char *buf = (const unsigned char *)text;
  if (size > SC_YAML_MAX_BYTES) {
    sc_error_set(err, "%s: larger than %zu MiB, the limit of a YAML input",
                 path, SC_YAML_MAX_BYTES >> 20);
    return NULL;
  }
  if (!check_bytes(path, buf, size, err)) return NULL;
  Doc doc;
  memset(&doc, 0, sizeof doc);
  scScenario *s = NULL;
  bool ok = build_doc(path, buf, size, &doc, err);
  if (ok && (!(s = calloc(1, sizeof *s)) || !(s->path = strdup(path)))) {
    sc_error_set(err, "%s: out of memory", path);
    ok = false;
  }
  if (ok) {
    Ctx c = {path, &doc, err, (int)line_at(buf, size, size)};
    ok = check_duplicates(path, &doc, c.lines, err) && parse_root(&c, s);
  }
  doc_free(&doc);
  if (!ok) {
    sc_scenario_free(s);
    return NULL;
  }
  return s;
}

void sc_scenario_free(scScenario *s) {
  if (!s) return;
  for (size_t i = 0; i < s->ninput; ++i) {
    free(s->input[i].name);
    free(s->input[i].t);
    free(s->input[i].v);
  }
  free(s->input);
  free(s->path);
  free(s);
}

const scScenarioInput *sc_scenario_find(const scScenario *s,
                                        const char *name) {
  for (size_t i = 0; i < s->ninput; ++i)
    if (s->input[i].name && strcmp(s->input[i].name, name) == 0)
      return &s->input[i];
  return NULL;
}

double sc_scenario_value(const scScenarioInput *in, double t, double *rate) {
  scTimeTable tab = {in->interp, in->n, in->t, in->v};
  return sc_time_table_value(&tab, t, rate);
}
