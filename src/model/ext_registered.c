// sidcar: elements of kinds a program registered (sidcar/model_ext.h): the
// registry, the parser's view of its element, and the model's storage.
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"
#include "sidcar/model_ext.h"

struct scExtElement {
  scLoader *ld;
  const scXmlElem *e;
  char ctx[200]; // "sidcar:toy 'name'" for messages
};

typedef struct Registered {
  const char *element;
  scExtParseFn parse;
  void (*free_data)(void *);
} Registered;

enum { kMaxRegistered = 32 };
static Registered registered[kMaxRegistered];
static int nregistered;

static const Registered *find(const char *element) {
  for (int i = 0; i < nregistered; ++i)
    if (strcmp(registered[i].element, element) == 0) return &registered[i];
  return NULL;
}

bool sc_model_register_ext(const char *element, scExtParseFn parse,
                           void (*free_data)(void *)) {
  if (!element || strncmp(element, "sidcar:", 7) != 0 || !element[7] ||
      !parse || find(element) || sc_ext_builtin(element) ||
      nregistered == kMaxRegistered)
    return false;
  registered[nregistered++] = (Registered){element, parse, free_data};
  return true;
}

bool sc_ext_registered_known(const char *element) { return find(element); }

void sc_ext_registered_names(char *out, size_t cap) {
  for (int i = 0; i < nregistered; ++i) {
    size_t used = strlen(out);
    snprintf(out + used, cap - used, ", %s", registered[i].element);
  }
}

bool sc_ext_registered_parse(scLoader *ld, const scXmlElem *e) {
  const Registered *r = find(e->name);
  scExtElement view = {ld, e, ""};
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(view.ctx, sizeof view.ctx, "%.60s '%.80s'", e->name, n);
  else snprintf(view.ctx, sizeof view.ctx, "%.60s", e->name);
  void *data = NULL;
  if (!r->parse(&view, &data)) {
    if (r->free_data) r->free_data(data);
    if (!ld->err->message[0])
      sc_ld_error(ld, e->line, "%s: not accepted by its parser", view.ctx);
    return false;
  }
  scModel *m = ld->m;
  scModelExt *x = sc_ld_push(ld, &m->ext, &m->next, sizeof *x);
  if (!x) {
    if (r->free_data) r->free_data(data);
    return false;
  }
  *x = (scModelExt){r->element, e->line, data, r->free_data};
  return true;
}

void sc_ext_registered_describe(const scModel *m, FILE *out) {
  for (int i = 0; i < nregistered; ++i) {
    int n = sc_model_ext_count(m, registered[i].element);
    if (n > 0) fprintf(out, "%-15s %d\n", registered[i].element, n);
  }
}

int sc_ext_line(const scExtElement *e) { return e->e->line; }

const char *sc_ext_attr(const scExtElement *e, const char *attr) {
  return sc_xml_attr(e->e, attr);
}

bool sc_ext_check_attrs(scExtElement *e, const char *const *allowed) {
  return sc_ld_known_attrs(e->ld, e->e, e->ctx, allowed, NULL) &&
         sc_ld_known_children(e->ld, e->e, e->ctx, NULL);
}

bool sc_ext_number(scExtElement *e, const char *attr, bool required,
                   double *out) {
  return sc_ld_number(e->ld, e->e, e->ctx, attr, required, out);
}

bool sc_ext_joint_attr(scExtElement *e, const char *attr, int *out) {
  return sc_ext_joint(e->ld, e->e, e->ctx, attr, ~0u, "any joint", out);
}

bool sc_ext_fail(scExtElement *e, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return sc_ld_error(e->ld, e->e->line, "%s: %s", e->ctx, msg);
}

int sc_model_ext_count(const scModel *m, const char *element) {
  int n = 0;
  for (int i = 0; i < m->next; ++i)
    if (strcmp(m->ext[i].element, element) == 0) ++n;
  return n;
}

const void *sc_model_ext_data(const scModel *m, const char *element, int i) {
  for (int k = 0; k < m->next; ++k)
    if (strcmp(m->ext[k].element, element) == 0 && i-- == 0)
      return m->ext[k].data;
  return NULL;
}

void sc_model_ext_free_all(scModel *m) {
  for (int i = 0; i < m->next; ++i)
    if (m->ext[i].free_data) m->ext[i].free_data(m->ext[i].data);
  free(m->ext);
  m->ext = NULL;
  m->next = 0;
}
