// The C element tree of an XML document, and the byte checks that run
// before TinyXML sees the text (see xml_tree.h).
#include "xml_tree.h"

#include <stdlib.h>
#include <string.h>

// --- byte checks -------------------------------------------------------------

// Length of the UTF-8 sequence at s (n bytes left), 0 if it is not valid.
static size_t utf8_len(const unsigned char *s, size_t n) {
  unsigned char c = s[0];
  if (c < 0x80) return 1;
  size_t need;
  unsigned char lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) need = 1;
  else if (c == 0xE0) { need = 2; lo = 0xA0; }
  else if (c >= 0xE1 && c <= 0xEC) need = 2;
  else if (c == 0xED) { need = 2; hi = 0x9F; }
  else if (c >= 0xEE && c <= 0xEF) need = 2;
  else if (c == 0xF0) { need = 3; lo = 0x90; }
  else if (c >= 0xF1 && c <= 0xF3) need = 3;
  else if (c == 0xF4) { need = 3; hi = 0x8F; }
  else return 0;
  if (n < need + 1) return 0;
  if (s[1] < lo || s[1] > hi) return 0;
  for (size_t i = 2; i <= need; ++i)
    if (s[i] < 0x80 || s[i] > 0xBF) return 0;
  return need + 1;
}

static bool starts(const char *t, size_t len, size_t i, const char *lit) {
  size_t n = strlen(lit);
  return len - i >= n && memcmp(t + i, lit, n) == 0;
}

// Index of the first occurrence of lit at or after i, or len.
static size_t find(const char *t, size_t len, size_t i, const char *lit) {
  size_t n = strlen(lit);
  for (; i + n <= len; ++i)
    if (memcmp(t + i, lit, n) == 0) return i;
  return len;
}

// Lines in t[from, to): LF, CR LF and a lone CR each end one (as TinyXML).
static int lines_in(const char *t, size_t len, size_t from, size_t to) {
  int n = 0;
  for (size_t i = from; i < to; ++i) {
    if (t[i] == '\n') ++n;
    else if (t[i] == '\r' && !(i + 1 < len && t[i + 1] == '\n')) ++n;
  }
  return n;
}

static bool is_name_start(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
         c >= 0x80;
}

bool sc_xml_prescan(const char *text, size_t len, const char *name,
                    scXmlPrescan *found, scError *err) {
  if (found) memset(found, 0, sizeof *found);
  const unsigned char *u = (const unsigned char *)text;
  int line = 1;
  for (size_t i = 0; i < len;) {
    unsigned char c = u[i];
    if (c == '\n' || (c == '\r' && !(i + 1 < len && u[i + 1] == '\n')))
      ++line;
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      sc_error_set(err, "%s:%d: %s byte 0x%02x: a URDF file is text", name,
                   line, c == 0 ? "NUL" : "control", c);
      return false;
    }
    size_t n = utf8_len(u + i, len - i);
    if (n == 0) {
      sc_error_set(err, "%s:%d: byte 0x%02x is not valid UTF-8", name, line,
                   c);
      return false;
    }
    i += n;
  }
  // Element nesting, identifying markup as TinyXML does; after the root
  // element only comments, processing instructions and white space (TinyXML
  // reads a second root element and drops trailing text in silence).
  int depth = 0;
  bool root_done = false;
  line = 1;
  size_t i = 0;
  while (i < len) {
    size_t lt = i;
    while (lt < len && text[lt] != '<') ++lt;
    if (root_done) {
      for (size_t k = i; k < lt; ++k) {
        char ch = text[k];
        if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r') continue;
        sc_error_set(err, "%s:%d: text after the root element: a URDF "
                          "file ends with its </robot>", name,
                     line + lines_in(text, len, i, k));
        return false;
      }
    }
    line += lines_in(text, len, i, lt);
    if (lt >= len) break;
    size_t end; // index after the markup
    if (starts(text, len, lt, "<!--")) {
      size_t close = find(text, len, lt + 4, "-->");
      end = close + 3;
      // XML forbids "--" inside a comment and a comment ending "--->";
      // TinyXML and urdfdom read both, ROS files have them: a warning.
      size_t dd = find(text, close, lt + 4, "--");
      if (dd >= close && close < len && close > lt + 4 &&
          text[close - 1] == '-')
        dd = close - 1;
      if (dd < close && found) {
        if (found->dashdash_comments++ == 0)
          found->dashdash_line = line + lines_in(text, len, lt, dd);
      }
    } else if (starts(text, len, lt, "<![CDATA[")) {
      end = find(text, len, lt + 9, "]]>") + 3;
    } else if (starts(text, len, lt, "<?") || starts(text, len, lt, "<!")) {
      end = find(text, len, lt + 2, ">") + 1;
    } else if (starts(text, len, lt, "</")) {
      if (depth > 0 && --depth == 0) root_done = true;
      end = find(text, len, lt + 2, ">") + 1;
    } else if (lt + 1 < len && is_name_start((unsigned char)text[lt + 1])) {
      // a start tag: up to '>' outside quotes; "/>" closes it at once
      if (root_done) {
        size_t k = lt + 1;
        while (k < len && k - lt < 40 && text[k] != '>' && text[k] != ' ' &&
               text[k] != '/' && text[k] != '\t' && text[k] != '\n' &&
               text[k] != '\r')
          ++k;
        sc_error_set(err, "%s:%d: a second root element <%.*s>: a URDF file "
                          "has one (<robot>)", name, line,
                     (int)(k - lt - 1), text + lt + 1);
        return false;
      }
      size_t j = lt + 1;
      char quote = 0;
      bool empty = false;
      for (; j < len; ++j) {
        char ch = text[j];
        if (quote) {
          if (ch == quote) quote = 0;
        } else if (ch == '"' || ch == '\'') {
          quote = ch;
        } else if (ch == '>') {
          empty = text[j - 1] == '/';
          break;
        }
      }
      if (empty && depth == 0) root_done = true;
      if (!empty && ++depth > SC_XML_MAX_DEPTH) {
        sc_error_set(err, "%s:%d: elements are nested more than %d deep",
                     name, line, SC_XML_MAX_DEPTH);
        return false;
      }
      end = j + 1;
    } else {
      end = lt + 1;
    }
    if (end > len) end = len;
    line += lines_in(text, len, lt, end);
    i = end;
  }
  return true;
}

// --- the tree ----------------------------------------------------------------

static char *dup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

scXmlElem *sc_xml_elem_new(scXmlElem *parent, const char *name, int line) {
  scXmlElem *e = calloc(1, sizeof *e);
  if (!e) return NULL;
  e->name = dup(name);
  e->line = line;
  e->parent = parent;
  if (!e->name) {
    free(e);
    return NULL;
  }
  if (parent) {
    scXmlElem **c =
        realloc(parent->child, (size_t)(parent->nchild + 1) * sizeof *c);
    if (!c) {
      free(e->name);
      free(e);
      return NULL;
    }
    parent->child = c;
    c[parent->nchild++] = e;
  }
  return e;
}

bool sc_xml_attr_add(scXmlElem *e, const char *name, const char *value) {
  scXmlAttr *a = realloc(e->attr, (size_t)(e->nattr + 1) * sizeof *a);
  if (!a) return false;
  e->attr = a;
  char *n = dup(name), *v = dup(value);
  if (!n || !v) {
    free(n);
    free(v);
    return false;
  }
  a[e->nattr].name = n;
  a[e->nattr].value = v;
  ++e->nattr;
  return true;
}

bool sc_xml_text_append(scXmlElem *e, const char *text) {
  size_t old = e->text ? strlen(e->text) : 0, add = strlen(text);
  char *t = realloc(e->text, old + add + (old ? 2 : 1));
  if (!t) return false;
  if (old) t[old++] = ' ';
  memcpy(t + old, text, add + 1);
  e->text = t;
  return true;
}

void sc_xml_free(scXmlElem *e) {
  if (!e) return;
  for (int i = 0; i < e->nchild; ++i) sc_xml_free(e->child[i]);
  for (int i = 0; i < e->nattr; ++i) {
    free(e->attr[i].name);
    free(e->attr[i].value);
  }
  free(e->child);
  free(e->attr);
  free(e->text);
  free(e->name);
  free(e);
}

const char *sc_xml_attr(const scXmlElem *e, const char *name) {
  for (int i = 0; i < e->nattr; ++i)
    if (strcmp(e->attr[i].name, name) == 0) return e->attr[i].value;
  return NULL;
}

const scXmlElem *sc_xml_child(const scXmlElem *e, const char *name) {
  return sc_xml_next(e, NULL, name);
}

const scXmlElem *sc_xml_next(const scXmlElem *e, const scXmlElem *after,
                             const char *name) {
  int i = 0;
  if (after) {
    while (i < e->nchild && e->child[i] != after) ++i;
    ++i;
  }
  for (; i < e->nchild; ++i)
    if (strcmp(e->child[i]->name, name) == 0) return e->child[i];
  return NULL;
}

int sc_xml_count(const scXmlElem *e, const char *name) {
  int n = 0;
  for (int i = 0; i < e->nchild; ++i)
    if (strcmp(e->child[i]->name, name) == 0) ++n;
  return n;
}
