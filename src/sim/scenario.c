// Scenario files: YAML time tables of commands, parsed with libyaml.
#include "sidcar/scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef struct Ctx {
  const char *path;
  yaml_document_t *doc;
  scError *err;
  int lines; // the file's: an empty node at its end is put on the last
} Ctx;

static int line_of(const yaml_node_t *n) { return (int)n->start_mark.line + 1; }

static bool fail(Ctx *c, const yaml_node_t *n, const char *what) {
  int line = n ? line_of(n) : 1;
  sc_error_set(c->err, "%s:%d: %s", c->path, line > c->lines ? c->lines : line,
               what);
  return false;
}

static const char *scalar(const yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value
                                          : NULL;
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

static const char *node_kind(const yaml_node_t *n) {
  return !n ? "nothing"
         : n->type == YAML_SEQUENCE_NODE ? "a list"
         : n->type == YAML_MAPPING_NODE  ? "a mapping"
         : !*n->data.scalar.value        ? "nothing (an empty value)"
                                         : "text";
}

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

static bool number(Ctx *c, const yaml_node_t *n, const char *what,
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

static bool parse_points(Ctx *c, const yaml_node_t *seq, scScenarioInput *in) {
  if (seq->type != YAML_SEQUENCE_NODE)
    return fail(c, seq, "points must be a list of [t, value] pairs");
  yaml_node_item_t *it = seq->data.sequence.items.start;
  size_t n = (size_t)(seq->data.sequence.items.top - it);
  if (n == 0) return fail(c, seq, "an input needs at least one point");
  in->t = malloc(n * sizeof *in->t);
  in->v = malloc(n * sizeof *in->v);
  if (!in->t || !in->v) return fail(c, seq, "out of memory");
  for (size_t i = 0; i < n; ++i) {
    yaml_node_t *pt = yaml_document_get_node(c->doc, it[i]);
    if (!pt || pt->type != YAML_SEQUENCE_NODE ||
        pt->data.sequence.items.top - pt->data.sequence.items.start != 2)
      return fail(c, pt ? pt : seq, "a point must be [t, value] (two "
                                    "numbers in brackets)");
    yaml_node_t *tn = yaml_document_get_node(c->doc, pt->data.sequence.items.start[0]);
    yaml_node_t *vn = yaml_document_get_node(c->doc, pt->data.sequence.items.start[1]);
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

static bool parse_input(Ctx *c, const char *name, const yaml_node_t *key,
                        const yaml_node_t *val, scScenarioInput *in) {
  in->name = strdup(name);
  in->line = line_of(key);
  in->interp = SC_INTERP_LINEAR;
  if (!in->name) return fail(c, key, "out of memory");
  if (val->type == YAML_SEQUENCE_NODE) return parse_points(c, val, in);
  if (val->type != YAML_MAPPING_NODE) {
    char msg[200];
    snprintf(msg, sizeof msg, "input '%s': an input is a list of [t, value] "
             "points or a mapping {interp, points}, not %s", shown(name).s,
             node_kind(val));
    return fail(c, val, msg);
  }
  const yaml_node_t *points = NULL;
  for (yaml_node_pair_t *p = val->data.mapping.pairs.start;
       p < val->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(c->doc, p->value);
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
  yaml_node_t *root = yaml_document_get_root_node(c->doc);
  if (!root || (root->type == YAML_SCALAR_NODE && !*scalar(root) &&
                root->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)) {
    sc_error_set(c->err, "%s:1: empty scenario: no duration, dt, slope or "
                 "inputs (an empty file, or nothing but comments)", c->path);
    return false;
  }
  if (root->type != YAML_MAPPING_NODE)
    return fail(c, root, "a scenario is a mapping (duration, dt, slope, "
                         "inputs)");
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start;
       p < root->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(c->doc, p->value);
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
      if (v->type != YAML_MAPPING_NODE) {
        char msg[200];
        snprintf(msg, sizeof msg, "inputs must be a mapping of input names "
                 "to tables, not %s", node_kind(v));
        return fail(c, v, msg);
      }
      size_t n = (size_t)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
      s->input = calloc(n + 1, sizeof *s->input);
      if (!s->input) return fail(c, v, "out of memory");
      for (yaml_node_pair_t *q = v->data.mapping.pairs.start;
           q < v->data.mapping.pairs.top; ++q) {
        yaml_node_t *ik = yaml_document_get_node(c->doc, q->key);
        yaml_node_t *iv = yaml_document_get_node(c->doc, q->value);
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

// The events, before the document: one document, no aliases, nesting at
// most kYamlMaxDepth. Linear in the file.
static bool check_events(const char *path, const unsigned char *buf,
                         size_t size, scError *err) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) {
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  yaml_parser_set_input_string(&p, buf, size);
  int depth = 0, docs = 0;
  bool ok = true, done = false;
  while (ok && !done) {
    yaml_event_t e;
    if (!yaml_parser_parse(&p, &e)) {
      yaml_fail(path, &p, buf, size, err);
      ok = false;
      break;
    }
    size_t line = e.start_mark.line + 1;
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
      if (++depth > kYamlMaxDepth) {
        sc_error_set(err, "%s:%zu: YAML nested deeper than %d levels", path,
                     line, kYamlMaxDepth);
        ok = false;
      }
      break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: --depth; break;
    case YAML_ALIAS_EVENT:
      sc_error_set(err, "%s:%zu: YAML aliases (*name) are not supported in "
                        "a scenario", path, line);
      ok = false;
      break;
    case YAML_STREAM_END_EVENT: done = true; break;
    default: break;
    }
    yaml_event_delete(&e);
  }
  yaml_parser_delete(&p);
  return ok;
}

static int cmp_key(const void *a, const void *b) {
  const yaml_node_t *x = *(const yaml_node_t *const *)a;
  const yaml_node_t *y = *(const yaml_node_t *const *)b;
  int c = strcmp((const char *)x->data.scalar.value,
                 (const char *)y->data.scalar.value);
  if (c) return c;
  return (x->start_mark.line > y->start_mark.line) -
         (x->start_mark.line < y->start_mark.line);
}

// No mapping of the document gives a key twice (libyaml keeps both; the
// last would win silently). Every node once: n log n.
static bool check_duplicates(const char *path, yaml_document_t *doc,
                             int lines, scError *err) {
  for (yaml_node_t *n = doc->nodes.start; n < doc->nodes.top; ++n) {
    if (n->type != YAML_MAPPING_NODE) continue;
    size_t count = (size_t)(n->data.mapping.pairs.top -
                            n->data.mapping.pairs.start);
    if (count < 2) continue;
    const yaml_node_t **keys = malloc(count * sizeof *keys);
    if (!keys) {
      sc_error_set(err, "%s: out of memory", path);
      return false;
    }
    size_t m = 0;
    for (yaml_node_pair_t *q = n->data.mapping.pairs.start;
         q < n->data.mapping.pairs.top; ++q) {
      const yaml_node_t *k = yaml_document_get_node(doc, q->key);
      if (k && k->type == YAML_SCALAR_NODE) keys[m++] = k;
    }
    qsort(keys, m, sizeof *keys, cmp_key);
    for (size_t i = 1; i < m; ++i) {
      if (strcmp((const char *)keys[i - 1]->data.scalar.value,
                 (const char *)keys[i]->data.scalar.value) != 0)
        continue;
      int at = line_of(keys[i]), first = line_of(keys[i - 1]);
      sc_error_set(err, "%s:%d: key '%s' is given twice (first at line "
                        "%d)", path, at > lines ? lines : at,
                   shown((const char *)keys[i]->data.scalar.value).s,
                   first > lines ? lines : first);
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
  scScenario *s = NULL;
  yaml_parser_t parser;
  yaml_document_t doc;
  bool parsed = false, ok = false;
  if (!check_bytes(path, buf, size, err) ||
      !check_events(path, buf, size, err))
    return NULL;
  s = calloc(1, sizeof *s);
  if (s && (s->path = strdup(path)) && yaml_parser_initialize(&parser)) {
    yaml_parser_set_input_string(&parser, buf, size);
    parsed = yaml_parser_load(&parser, &doc);
    if (!parsed) {
      yaml_fail(path, &parser, buf, size, err);
    } else {
      Ctx c = {path, &doc, err, (int)line_at(buf, size, size)};
      ok = check_duplicates(path, &doc, c.lines, err) && parse_root(&c, s);
      yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
  } else {
    sc_error_set(err, "%s: out of memory", path);
  }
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
