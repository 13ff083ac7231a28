// The hardened YAML reader: libyaml's events into a compact tree (see
// sidcar/yaml_doc.h).
#include "sidcar/yaml_doc.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef scYamlNode Node;
typedef scYamlDoc Doc;
typedef enum NodeType { SCALAR = SC_YAML_SCALAR, SEQUENCE = SC_YAML_SEQUENCE,
                        MAPPING = SC_YAML_MAPPING } NodeType;

static const char *text_of(const Doc *d, const Node *n) {
  return sc_yaml_text(d, n);
}

static const Node *kid(const Doc *d, const Node *n, size_t i) {
  return sc_yaml_kid(d, n, i);
}

scYamlShown sc_yaml_shown(const char *text) {
  scYamlShown o;
  size_t n = 0;
  for (; text && text[n] && n < 40; ++n) {
    unsigned char ch = (unsigned char)text[n];
    o.s[n] = ch < 0x20 || ch == 0x7f ? '?' : (char)ch;
  }
  if (text && text[n]) o.s[n++] = '~'; // cut
  o.s[n] = 0;
  return o;
}

// A decimal number as written by people: [+-]digits[.digits][e[+-]digits]
// (either side of the point may be empty, not both). Not YAML 1.1's
// 0x1f, 0o17, 1_000 or strtod's hex floats, nan and inf.
bool sc_yaml_decimal(const char *s) {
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
bool sc_yaml_non_finite_word(const char *s) {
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

// Limits of the reader: a scenario nests 4 deep (root, inputs, an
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

void sc_yaml_doc_free(Doc *d) {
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
static bool build_doc(const char *path, const char *what,
                      const unsigned char *buf, size_t size, Doc *d,
                      scError *err) {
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
        sc_error_set(err, "%s:%zu: a second YAML document: %s is one "
                          "document", path, line, what);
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
                        "%s", path, line, what);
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
                   sc_yaml_shown(keys[j].text).s, first > lines ? lines : first);
      free(keys);
      return false;
    }
    free(keys);
  }
  return true;
}

bool sc_yaml_doc_load(const char *path, const char *what, Doc *d,
                      scError *err) {
  memset(d, 0, sizeof *d);
  d->root = UINT32_MAX;
  size_t size = 0;
  unsigned char *buf = read_all(path, &size, err);
  if (!buf) return false;
  bool ok = sc_yaml_doc_read((const char *)buf, size, path, what, d, err);
  free(buf);
  return ok;
}

bool sc_yaml_doc_read(const char *text, size_t size, const char *path,
                      const char *what, Doc *d, scError *err) {
  memset(d, 0, sizeof *d);
  d->root = UINT32_MAX;
  const unsigned char *buf = (const unsigned char *)text;
  if (size > SC_YAML_MAX_BYTES) {
    sc_error_set(err, "%s: larger than %zu MiB, the limit of a YAML input",
                 path, SC_YAML_MAX_BYTES >> 20);
    return false;
  }
  if (!check_bytes(path, buf, size, err)) return false;
  d->lines = (int)line_at(buf, size, size);
  return build_doc(path, what, buf, size, d, err) &&
         check_duplicates(path, d, d->lines, err);
}
