// --set NAME=VALUE: finding the attribute in the XML tree and editing the
// file's text (see override.h).
#include "override.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "urdf_adapter.h"
#include "xml_tree.h"

// Short forms of the standard URDF values: NAME.mass is NAME.inertial.
// mass.value, NAME.ixx is NAME.inertial.inertia.ixx, NAME.lower is
// NAME.limit.lower ...
typedef struct ShortForm {
  const char *tag, *attr, *path;
} ShortForm;

static const ShortForm kShort[] = {
    {"link", "mass", "inertial.mass.value"},
    {"link", "ixx", "inertial.inertia.ixx"},
    {"link", "ixy", "inertial.inertia.ixy"},
    {"link", "ixz", "inertial.inertia.ixz"},
    {"link", "iyy", "inertial.inertia.iyy"},
    {"link", "iyz", "inertial.inertia.iyz"},
    {"link", "izz", "inertial.inertia.izz"},
    {"joint", "lower", "limit.lower"},
    {"joint", "upper", "limit.upper"},
    {"joint", "effort", "limit.effort"},
    {"joint", "velocity", "limit.velocity"},
    {"joint", "damping", "dynamics.damping"},
    {"joint", "friction", "dynamics.friction"},
};

// The attributes a standard URDF element may be given where the file
// leaves them out (anything else must already be there: urdfdom ignores
// unknown attributes, so adding one would have no effect).
typedef struct UrdfAttrs {
  const char *tag;
  const char *const attrs[7];
} UrdfAttrs;

static const UrdfAttrs kUrdfAttrs[] = {
    {"mass", {"value", NULL}},
    {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz", NULL}},
    {"limit", {"lower", "upper", "effort", "velocity", NULL}},
    {"dynamics", {"damping", "friction", NULL}},
    {"origin", {"xyz", "rpy", NULL}},
    {"axis", {"xyz", NULL}},
};

typedef struct Target {
  const scXmlElem *elem; // the element whose attribute is set
  const char *attr;      // its name (points into the override's name)
  size_t attr_len;
  int order;             // the element's place in document order
} Target;

static bool fail(scError *err, const scOverride *o, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static bool fail(scError *err, const scOverride *o, const char *fmt, ...) {
  char what[900];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  sc_error_set(err, "option --set %.200s=%.100s: %s", o->name, o->value,
               what);
  return false;
}

// The name an element goes by: its name attribute, else its joint (the
// default of sid, drive, tire, damper), else its kind (sidcar:engine).
static const char *elem_name(const scXmlElem *e) {
  const char *n = sc_xml_attr(e, "name");
  if (!n) n = sc_xml_attr(e, "joint");
  if (!n && strncmp(e->name, "sidcar:", 7) == 0) n = e->name + 7;
  return n;
}

// Tag for a kind word: link and joint are URDF's, others sidcar:KIND.
static void kind_tag(const char *kind, size_t len, char *tag, size_t cap) {
  if ((len == 4 && strncmp(kind, "link", 4) == 0) ||
      (len == 5 && strncmp(kind, "joint", 5) == 0))
    snprintf(tag, cap, "%.*s", (int)len, kind);
  else
    snprintf(tag, cap, "sidcar:%.*s", (int)len, kind);
}

// Appends "a, b, c" (at most max names, then "..."): names for messages.
static void list_add(char *list, size_t cap, int *count, const char *name) {
  enum { kMaxListed = 16 };
  size_t used = strlen(list);
  if (*count == kMaxListed) snprintf(list + used, cap - used, ", ...");
  else if (*count < kMaxListed)
    snprintf(list + used, cap - used, "%s%s", *count ? ", " : "", name);
  ++*count;
}

// A child's selector: its tag where it is the only one with it, else its
// axis, side or name attribute, blanks as '+'.
static void selector(const scXmlElem *parent, const scXmlElem *c, char *out,
                     size_t cap) {
  static const char *const keys[] = {"axis", "side", "name"};
  out[0] = 0;
  if (sc_xml_count(parent, c->name) == 1) {
    snprintf(out, cap, "%s", c->name);
    return;
  }
  for (int k = 0; k < 3; ++k) {
    const char *v = sc_xml_attr(c, keys[k]);
    if (!v) continue;
    size_t o = 0;
    bool blank = true;
    for (const char *p = v; *p && o + 1 < cap; ++p) {
      bool b = *p == ' ' || *p == '\t' || *p == '\n' || *p == '\r';
      if (b) {
        if (!blank && o + 1 < cap) out[o++] = '+';
        blank = true;
        continue;
      }
      out[o++] = *p;
      blank = false;
    }
    while (o > 0 && out[o - 1] == '+') --o;
    out[o] = 0;
    return;
  }
  snprintf(out, cap, "%s", c->name);
}

// Document order of e (the n-th start tag of the text), counting from 0.
static bool find_order(const scXmlElem *at, const scXmlElem *e, int *count) {
  if (at == e) return true;
  ++*count;
  for (int i = 0; i < at->nchild; ++i)
    if (find_order(at->child[i], e, count)) return true;
  return false;
}

// Resolves o against the document: the element and attribute it sets.
static bool resolve(const scXmlElem *doc, const scXmlElem *robot,
                    const char *file, const scOverride *o, Target *t,
                    scError *err) {
  const char *name = o->name;
  // An optional KIND: prefix (a word before the first '.' and ':').
  const char *colon = strchr(name, ':');
  const char *dot = strchr(name, '.');
  char tag[80] = "";
  const char *rest = name;
  if (colon && (!dot || colon < dot)) {
    kind_tag(name, (size_t)(colon - name), tag, sizeof tag);
    rest = colon + 1;
    bool known = strcmp(tag, "link") == 0 || strcmp(tag, "joint") == 0;
    for (int i = 0; !known && i < robot->nchild; ++i)
      known = strcmp(robot->child[i]->name, tag) == 0;
    if (!known)
      return fail(err, o, "%s has no <%s> element (kinds: link, joint, or "
                  "a sidcar: element's, e.g. bushing:NAME)", file, tag);
  }
  // The element whose name is the longest prefix of rest followed by '.'.
  const scXmlElem *best = NULL, *clash = NULL;
  size_t best_len = 0;
  char names[600] = "";
  int nnames = 0;
  for (int i = 0; i < robot->nchild; ++i) {
    const scXmlElem *e = robot->child[i];
    bool eligible = tag[0] ? strcmp(e->name, tag) == 0
                           : strncmp(e->name, "sidcar:", 7) == 0;
    const char *en = eligible ? elem_name(e) : NULL;
    if (!en) continue;
    list_add(names, sizeof names, &nnames, en);
    size_t n = strlen(en);
    if (strncmp(rest, en, n) != 0 || rest[n] != '.') continue;
    if (n > best_len || !best) {
      best = e, best_len = n, clash = NULL;
    } else if (n == best_len && strcmp(e->name, best->name) != 0) {
      clash = e;
    }
  }
  if (!best) {
    if (!dot)
      return fail(err, o, "NAME is ELEMENT.ATTRIBUTE (e.g. "
                  "mount_engine.z.k, link:block.mass)");
    return fail(err, o, "unknown element: %s has no %s named '%.*s' (%s: "
                "%s)", file, tag[0] ? tag : "sidcar: element",
                (int)(strcspn(rest, ".")), rest,
                tag[0] ? "named" : "sidcar: elements",
                nnames ? names : "none");
  }
  if (clash)
    return fail(err, o, "both <%s> and <%s> are named '%.*s': write "
                "%s:%.*s... or %s:%.*s...", best->name, clash->name,
                (int)best_len, rest, best->name + 7, (int)best_len, rest,
                clash->name + 7, (int)best_len, rest);
  const char *path = rest + best_len + 1;
  const scXmlElem *e = best;
  for (size_t i = 0; i < sizeof kShort / sizeof kShort[0]; ++i)
    if (strcmp(e->name, kShort[i].tag) == 0 &&
        strcmp(path, kShort[i].attr) == 0)
      path = kShort[i].path;
  // Down the children: every part but the last selects one.
  for (;;) {
    const char *d = strchr(path, '.');
    if (!d) break;
    size_t n = (size_t)(d - path);
    const scXmlElem *found = NULL;
    int nfound = 0;
    char kids[600] = "";
    int nkids = 0;
    for (int i = 0; i < e->nchild; ++i) {
      char sel[200];
      selector(e, e->child[i], sel, sizeof sel);
      list_add(kids, sizeof kids, &nkids, sel);
      if (strlen(sel) == n && strncmp(sel, path, n) == 0)
        found = e->child[i], ++nfound;
    }
    if (!found)
      return fail(err, o, "unknown element: <%s>%s%s%s (line %d) has no "
                  "child '%.*s' (children: %s)", e->name,
                  e == best ? " '" : "", e == best ? elem_name(e) : "",
                  e == best ? "'" : "", e->line, (int)n, path,
                  nkids ? kids : "none");
    if (nfound > 1)
      return fail(err, o, "<%s> (line %d) has %d children '%.*s'", e->name,
                  e->line, nfound, (int)n, path);
    e = found;
    path = d + 1;
  }
  if (!*path) return fail(err, o, "no attribute after the last '.'");
  if (strcmp(path, "name") == 0 && e == best)
    return fail(err, o, "the name identifies the element; it cannot be set");
  // A standard URDF element gets only the attributes urdfdom reads.
  bool in_sidcar = false;
  for (const scXmlElem *p = e; p; p = p->parent)
    in_sidcar |= strncmp(p->name, "sidcar:", 7) == 0;
  if (!in_sidcar && !sc_xml_attr(e, path)) {
    const UrdfAttrs *u = NULL;
    for (size_t i = 0; i < sizeof kUrdfAttrs / sizeof kUrdfAttrs[0]; ++i)
      if (strcmp(e->name, kUrdfAttrs[i].tag) == 0) u = &kUrdfAttrs[i];
    bool ok = false;
    char known[300] = "";
    int nknown = 0;
    for (int i = 0; u && u->attrs[i]; ++i) {
      ok |= strcmp(u->attrs[i], path) == 0;
      list_add(known, sizeof known, &nknown, u->attrs[i]);
    }
    for (size_t i = 0; e == best && i < sizeof kShort / sizeof kShort[0];
         ++i)
      if (strcmp(e->name, kShort[i].tag) == 0)
        list_add(known, sizeof known, &nknown, kShort[i].attr);
    for (int i = 0; !u && i < e->nattr; ++i)
      if (strcmp(e->attr[i].name, "name") != 0)
        list_add(known, sizeof known, &nknown, e->attr[i].name);
    if (!ok)
      return fail(err, o, "unknown attribute: <%s> (line %d) has no "
                  "attribute '%s' (known: %s)", e->name, e->line, path,
                  nknown ? known : "none");
  }
  for (const char *p = o->value; *p; ++p)
    if ((unsigned char)*p < 0x20)
      return fail(err, o, "bad value: it holds a control character");
  t->elem = e;
  t->attr = path;
  t->attr_len = strlen(path);
  t->order = 0;
  for (int i = 0; i < doc->nchild; ++i)
    if (find_order(doc->child[i], e, &t->order)) return true;
  return fail(err, o, "internal: element not in the document");
}

// --- the text ---------------------------------------------------------------

// Skips past `end` from p; NULL if it never comes.
static const char *skip_past(const char *p, const char *stop, const char *end) {
  size_t n = strlen(end);
  for (; p + n <= stop; ++p)
    if (memcmp(p, end, n) == 0) return p + n;
  return NULL;
}

static bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// The span of the order-th start tag: *tag at its '<', *tag_end at its '>'
// (or the '/' of "/>"). False if there is none (the text is not the XML
// the tree came from).
static bool find_tag(const char *s, size_t len, int order, const char **tag,
                     const char **tag_end) {
  const char *p = s, *stop = s + len;
  int seen = 0;
  while (p < stop) {
    if (*p != '<') {
      ++p;
      continue;
    }
    if (stop - p >= 4 && memcmp(p, "<!--", 4) == 0) {
      p = skip_past(p + 4, stop, "-->");
    } else if (stop - p >= 9 && memcmp(p, "<![CDATA[", 9) == 0) {
      p = skip_past(p + 9, stop, "]]>");
    } else if (stop - p >= 2 && p[1] == '?') {
      p = skip_past(p + 2, stop, "?>");
    } else if (stop - p >= 2 && (p[1] == '!' || p[1] == '/')) {
      int depth = 0; // a DOCTYPE's internal subset [ ... ]
      for (++p; p < stop && (*p != '>' || depth > 0); ++p)
        depth += *p == '[' ? 1 : *p == ']' ? -1 : 0;
      if (p < stop) ++p;
    } else {
      const char *start = p++;
      while (p < stop && *p != '>') {
        if (*p == '"' || *p == '\'') {
          const char *q = memchr(p + 1, *p, (size_t)(stop - p - 1));
          if (!q) return false;
          p = q;
        }
        ++p;
      }
      if (p >= stop) return false;
      if (seen++ == order) {
        *tag = start;
        *tag_end = p[-1] == '/' ? p - 1 : p;
        return true;
      }
      ++p;
    }
    if (!p) return false;
  }
  return false;
}

// In the start tag [tag, tag_end): the value of attribute attr with its
// quotes, [*v, *v_end); false if the tag does not have it.
static bool find_attr(const char *tag, const char *tag_end, const char *attr,
                      size_t attr_len, const char **v, const char **v_end) {
  const char *p = tag + 1;
  while (p < tag_end && !is_space(*p)) ++p; // the tag's name
  for (;;) {
    while (p < tag_end && is_space(*p)) ++p;
    if (p >= tag_end) return false;
    const char *n = p;
    while (p < tag_end && !is_space(*p) && *p != '=') ++p;
    size_t nlen = (size_t)(p - n);
    while (p < tag_end && is_space(*p)) ++p;
    if (p >= tag_end || *p != '=') return false;
    ++p;
    while (p < tag_end && is_space(*p)) ++p;
    const char *vs = p;
    if (p < tag_end && (*p == '"' || *p == '\'')) {
      const char *q = memchr(p + 1, *p, (size_t)(tag_end - p - 1));
      if (!q) return false;
      p = q + 1;
    } else {
      while (p < tag_end && !is_space(*p)) ++p;
    }
    if (nlen == attr_len && memcmp(n, attr, nlen) == 0) {
      *v = vs;
      *v_end = p;
      return true;
    }
  }
}

typedef struct Edit {
  size_t at, cut; // replace text[at, at + cut)
  char *with;
} Edit;

static int edit_cmp(const void *a, const void *b) {
  const Edit *x = a, *y = b;
  return (x->at < y->at) - (x->at > y->at); // last first
}

// ATTR="VALUE" (lead: a blank first), the value escaped for XML.
static char *quoted(const char *attr, size_t attr_len, const char *value,
                    bool lead) {
  size_t cap = attr_len + 6 * strlen(value) + 5;
  char *s = malloc(cap);
  if (!s) return NULL;
  size_t o = 0;
  if (lead) s[o++] = ' ';
  if (attr) {
    memcpy(s + o, attr, attr_len);
    o += attr_len;
    s[o++] = '=';
  }
  s[o++] = '"';
  for (const char *p = value; *p; ++p) {
    const char *ent = *p == '&' ? "&amp;" : *p == '<' ? "&lt;"
                    : *p == '>' ? "&gt;" : *p == '"' ? "&quot;" : NULL;
    if (ent) {
      memcpy(s + o, ent, strlen(ent));
      o += strlen(ent);
    } else {
      s[o++] = *p;
    }
  }
  s[o++] = '"';
  s[o] = 0;
  return s;
}

bool sc_override_text(const char *xml, size_t len, const char *name,
                      const scOverride *ov, int n, char **out,
                      size_t *out_len, int *lines, scError *err) {
  *out = NULL;
  if (!sc_xml_prescan(xml, len, name, NULL, err)) return false;
  scXmlElem *doc = sc_tinyxml_read(xml, len, name, err);
  if (!doc) return false;
  const scXmlElem *robot = sc_xml_child(doc, "robot");
  Target *t = calloc((size_t)n + 1, sizeof *t);
  Edit *ed = calloc((size_t)n + 1, sizeof *ed);
  bool ok = t && ed;
  if (!ok) sc_error_set(err, "%s: out of memory", name);
  if (ok && !robot) {
    sc_error_set(err, "option --set: %s has no <robot> element", name);
    ok = false;
  }
  for (int i = 0; ok && i < n; ++i) {
    ok = resolve(doc, robot, name, &ov[i], &t[i], err);
    for (int j = 0; ok && j < i; ++j)
      if (t[j].elem == t[i].elem && t[j].attr_len == t[i].attr_len &&
          memcmp(t[j].attr, t[i].attr, t[i].attr_len) == 0)
        ok = fail(err, &ov[i], "sets the same attribute as --set %s",
                  ov[j].name);
    if (ok) lines[i] = t[i].elem->line;
  }
  size_t grown = 0;
  for (int i = 0; ok && i < n; ++i) {
    const char *tag, *tag_end, *v, *v_end;
    if (!find_tag(xml, len, t[i].order, &tag, &tag_end)) {
      ok = fail(err, &ov[i], "internal: <%s> (line %d) not found in the "
                "text", t[i].elem->name, t[i].elem->line);
      break;
    }
    if (find_attr(tag, tag_end, t[i].attr, t[i].attr_len, &v, &v_end)) {
      ed[i].at = (size_t)(v - xml);
      ed[i].cut = (size_t)(v_end - v);
      ed[i].with = quoted(NULL, 0, ov[i].value, false);
    } else {
      ed[i].at = (size_t)(tag_end - xml);
      ed[i].with = quoted(t[i].attr, t[i].attr_len, ov[i].value, true);
    }
    if (!ed[i].with) {
      sc_error_set(err, "%s: out of memory", name);
      ok = false;
    } else {
      grown += strlen(ed[i].with);
    }
  }
  char *s = ok ? malloc(len + grown + 1) : NULL;
  if (ok && !s) {
    sc_error_set(err, "%s: out of memory", name);
    ok = false;
  }
  if (ok) {
    // Edits from the end of the text: earlier offsets stay valid.
    qsort(ed, (size_t)n, sizeof *ed, edit_cmp);
    memcpy(s, xml, len);
    size_t cur = len;
    for (int i = 0; i < n; ++i) {
      size_t w = strlen(ed[i].with);
      memmove(s + ed[i].at + w, s + ed[i].at + ed[i].cut,
              cur - ed[i].at - ed[i].cut);
      memcpy(s + ed[i].at, ed[i].with, w);
      cur = cur - ed[i].cut + w;
    }
    s[cur] = 0;
    *out = s;
    *out_len = cur;
  }
  for (int i = 0; ed && i < n; ++i) free(ed[i].with);
  free(ed);
  free(t);
  sc_xml_free(doc);
  return ok;
}

void sc_override_blame(const scOverride *ov, int n, const int *lines,
                       const char *name, scError *err) {
  char msg[sizeof err->message];
  snprintf(msg, sizeof msg, "%s", err->message);
  size_t nl = strlen(name);
  int line = 0;
  if (strncmp(msg, name, nl) == 0 && msg[nl] == ':')
    line = atoi(msg + nl + 1);
  for (int i = 0; i < n; ++i) {
    if (line > 0 && lines[i] == line) {
      sc_error_set(err, "option --set %.200s=%.100s: %s", ov[i].name,
                   ov[i].value, msg);
      return;
    }
  }
  char with[600] = "";
  for (int i = 0; i < n; ++i) {
    size_t used = strlen(with);
    snprintf(with + used, sizeof with - used, "%s--set %s=%s",
             i ? ", " : "", ov[i].name, ov[i].value);
  }
  sc_error_set(err, "%s (the file with %s)", msg, with);
}

// --- the names the file offers (sc_model_settable) ----------------------------

// `*` any run, `?` one character, the rest literal.
static bool glob(const char *p, const char *s) {
  for (; *p; ++p, ++s) {
    if (*p == '*') {
      for (const char *t = s;; ++t) {
        if (glob(p + 1, t)) return true;
        if (!*t) return false;
      }
    }
    if (!*s || (*p != '?' && *p != *s)) return false;
  }
  return !*s;
}

typedef struct Names {
  const char *pattern;
  char **v;
  int n;
  bool oom;
} Names;

static void offer(Names *ns, const char *name) {
  if (ns->oom || !glob(ns->pattern, name)) return;
  char **grown = realloc(ns->v, (size_t)(ns->n + 1) * sizeof *grown);
  char *copy = grown ? strdup(name) : NULL;
  if (grown) ns->v = grown;
  if (!copy) {
    ns->oom = true;
    return;
  }
  ns->v[ns->n++] = copy;
}

// prefix.ATTR for every attribute of e, then each child's under
// prefix.SELECTOR.
static void offer_tree(Names *ns, const scXmlElem *e, const char *prefix,
                       bool top) {
  char name[600];
  for (int i = 0; i < e->nattr; ++i) {
    if (top && strcmp(e->attr[i].name, "name") == 0) continue;
    snprintf(name, sizeof name, "%s.%s", prefix, e->attr[i].name);
    offer(ns, name);
  }
  for (int i = 0; i < e->nchild; ++i) {
    char sel[200];
    selector(e, e->child[i], sel, sizeof sel);
    snprintf(name, sizeof name, "%s.%s", prefix, sel);
    offer_tree(ns, e->child[i], name, false);
  }
}

bool sc_model_settable(const char *path, const char *pattern, char ***names,
                       int *n, scError *err) {
  *names = NULL;
  *n = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    sc_error_set(err, "%s: cannot open", path);
    return false;
  }
  char *buf = NULL;
  size_t len = 0, cap = 0, got;
  do {
    if (len == cap) {
      char *more = cap < (64u << 20) ? realloc(buf, cap ? 2 * cap : 65536)
                                     : NULL;
      if (!more) {
        free(buf);
        fclose(f);
        sc_error_set(err, "%s: too large or out of memory", path);
        return false;
      }
      buf = more;
      cap = cap ? 2 * cap : 65536;
    }
    got = fread(buf + len, 1, cap - len, f);
    len += got;
  } while (got > 0);
  fclose(f);
  scXmlElem *doc = sc_xml_prescan(buf, len, path, NULL, err)
                       ? sc_tinyxml_read(buf, len, path, err)
                       : NULL;
  free(buf);
  if (!doc) return false;
  const scXmlElem *robot = sc_xml_child(doc, "robot");
  Names ns = {pattern, NULL, 0, false};
  for (int i = 0; robot && i < robot->nchild; ++i) {
    const scXmlElem *e = robot->child[i];
    const char *en = elem_name(e);
    char prefix[300];
    if (en && strncmp(e->name, "sidcar:", 7) == 0) {
      offer_tree(&ns, e, en, true);
    } else if (en && (strcmp(e->name, "link") == 0 ||
                      strcmp(e->name, "joint") == 0)) {
      snprintf(prefix, sizeof prefix, "%s:%s", e->name, en);
      for (size_t k = 0; k < sizeof kShort / sizeof kShort[0]; ++k) {
        if (strcmp(kShort[k].tag, e->name) != 0) continue;
        // the short form where the file has what it stands for
        const scXmlElem *at = e;
        char path_buf[64];
        snprintf(path_buf, sizeof path_buf, "%s", kShort[k].path);
        char *part = path_buf, *dot;
        while (at && (dot = strchr(part, '.'))) {
          *dot = 0;
          at = sc_xml_child(at, part);
          part = dot + 1;
        }
        if (!at) continue;
        char name[400];
        snprintf(name, sizeof name, "%s.%s", prefix, kShort[k].attr);
        offer(&ns, name);
      }
    }
  }
  sc_xml_free(doc);
  if (ns.oom) {
    sc_model_settable_free(ns.v, ns.n);
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  *names = ns.v;
  *n = ns.n;
  return true;
}

void sc_model_settable_free(char **names, int n) {
  for (int i = 0; i < n; ++i) free(names[i]);
  free(names);
}
