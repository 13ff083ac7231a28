// sc_model_load_urdf / sc_model_load_urdf_string: the loader's stages in
// order (see loader.h). Never aborts on user data: NULL and a
// "file:line: what is wrong" message.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include "loader.h"
#include "override.h"
#include "sidcar/model.h"
#include "urdf_adapter.h"

// Larger files are not URDF written by people (nor by xacro).
static const long kMaxFileBytes = 64L << 20;

// urdfdom's messages name elements as "joint [x]" or "link [x]": the line
// of the first such name, else the <robot> line.
static int guess_line(const scLoader *ld, const char *msg) {
  for (const char *p = strchr(msg, '['); p; p = strchr(p + 1, '[')) {
    const char *q = strchr(p + 1, ']');
    if (!q || q - p > 200) continue;
    char name[256];
    memcpy(name, p + 1, (size_t)(q - p - 1));
    name[q - p - 1] = 0;
    int j = sc_names_find(&ld->joint_ix, name);
    if (j >= 0) return ld->m->joint[j].line;
    int l = sc_names_find(&ld->link_ix, name);
    if (l >= 0) return ld->m->link[l].line;
  }
  return ld->robot ? ld->robot->line : 0;
}

static bool run_urdfdom(scLoader *ld, const char *xml, size_t len) {
  scError uerr = {{0}};
  if (sc_urdfdom_read(xml, len, ld->m, &uerr)) return true;
  return sc_ld_error(ld, guess_line(ld, uerr.message), "urdfdom rejects the "
                     "file: %s", uerr.message);
}

typedef struct DiagKey {
  int line, index;
} DiagKey;

static int diag_cmp(const void *a, const void *b) {
  const DiagKey *x = a, *y = b;
  if (x->line != y->line) return (x->line > y->line) - (x->line < y->line);
  return (x->index > y->index) - (x->index < y->index);
}

// Diagnostics in file order (stable).
static bool sort_diagnostics(scLoader *ld) {
  scModel *m = ld->m;
  if (m->ndiag < 2) return true;
  DiagKey *k = malloc((size_t)m->ndiag * sizeof *k);
  scDiagnostic *d = malloc((size_t)m->ndiag * sizeof *d);
  if (!k || !d) {
    free(k);
    free(d);
    return sc_ld_oom(ld);
  }
  for (int i = 0; i < m->ndiag; ++i) {
    k[i].line = ld->diag_line[i];
    k[i].index = i;
  }
  qsort(k, (size_t)m->ndiag, sizeof *k, diag_cmp);
  for (int i = 0; i < m->ndiag; ++i) d[i] = m->diag[k[i].index];
  memcpy(m->diag, d, (size_t)m->ndiag * sizeof *d);
  free(k);
  free(d);
  return true;
}

// What the byte checks let through with a warning (not blocking a run).
static bool warn_prescan(scLoader *ld, const scXmlPrescan *pre) {
  if (pre->dashdash_comments == 0) return true;
  int more = pre->dashdash_comments - 1;
  if (more == 0)
    return sc_ld_warn(ld, pre->dashdash_line, false,
                      "an XML comment contains '--' (not valid XML; read "
                      "as a comment all the same)");
  return sc_ld_warn(ld, pre->dashdash_line, false,
                    "an XML comment contains '--' (not valid XML; read as a "
                    "comment all the same), and %d more comment%s after it",
                    more, more == 1 ? "" : "s");
}

static void loader_free(scLoader *ld) {
  sc_xml_free((scXmlElem *)ld->doc);
  free(ld->link_xml);
  free(ld->joint_xml);
  sc_names_free(&ld->link_ix);
  sc_names_free(&ld->joint_ix);
  free(ld->mat);
  for (int k = 0; k < 2; ++k) {
    free(ld->kept[k]);
    free(ld->kept_first[k]);
    free(ld->kept_count[k]);
  }
  free(ld->pose0);
  free(ld->diag_line);
}

// --set: the edited text is loaded like a file (override.h).
static scModel *load_set(const char *xml, size_t len, const char *name,
                         const char *base_dir, const scLoadOptions *opt,
                         const scOverride *ov, int n, scError *err) {
  if (n <= 0)
    return sc_model_load_urdf_string(xml, len, name, base_dir, opt, err);
  scError local = {{0}};
  if (!err) err = &local;
  int *lines = calloc((size_t)n, sizeof *lines);
  char *edited = NULL;
  size_t edited_len = 0;
  scModel *m = NULL;
  if (!lines) sc_error_set(err, "%s: out of memory", name);
  else if (sc_override_text(xml, len, name, ov, n, &edited, &edited_len,
                            lines, err)) {
    m = sc_model_load_urdf_string(edited, edited_len, name, base_dir, opt,
                                  err);
    if (!m) sc_override_blame(ov, n, lines, name, err);
  }
  free(edited);
  free(lines);
  return m;
}

scModel *sc_model_load_urdf_string(const char *xml, size_t len,
                                   const char *name, const char *base_dir,
                                   const scLoadOptions *opt, scError *err) {
  if (!name) name = "<string>";
  if (!base_dir || !*base_dir) base_dir = ".";
  scLoader ld;
  memset(&ld, 0, sizeof ld);
  scError local = {{0}};
  ld.err = err ? err : &local;
  ld.err->message[0] = 0;
  ld.file = name;
  ld.base_dir = base_dir;
  ld.package_path = opt && opt->package_path ? opt->package_path
                                              : getenv("ROS_PACKAGE_PATH");
  if (!xml) {
    sc_ld_error(&ld, 0, "no text");
    return NULL;
  }
  ld.m = calloc(1, sizeof *ld.m);
  if (!ld.m) {
    sc_ld_oom(&ld);
    return NULL;
  }
  scModel *m = ld.m;
  scXmlPrescan pre;
  bool ok = (m->path = sc_ld_strdup(&ld, name)) != NULL &&
            sc_xml_prescan(xml, len, name, &pre, ld.err) &&
            warn_prescan(&ld, &pre) &&
            (ld.doc = sc_tinyxml_read(xml, len, name, ld.err)) != NULL &&
            sc_urdf_check(&ld) &&
            (m->name = sc_ld_strdup(&ld, sc_xml_attr(ld.robot, "name"))) &&
            sc_urdf_tree(&ld) && run_urdfdom(&ld, xml, len) &&
            sc_geom_finish(&ld) && sc_body_build(&ld) && sc_ext_load(&ld) &&
            sort_diagnostics(&ld);
  loader_free(&ld);
  if (!ok) {
    if (!ld.err->message[0]) sc_ld_error(&ld, 0, "cannot be loaded");
    sc_model_free(m);
    return NULL;
  }
  return m;
}

scModel *sc_model_load_urdf(const char *path, const scLoadOptions *opt,
                            scError *err) {
  return sc_model_load_urdf_set(path, opt, NULL, 0, err);
}

scModel *sc_model_load_urdf_set(const char *path, const scLoadOptions *opt,
                                const scOverride *ov, int n, scError *err) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    sc_error_set(err, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    fclose(f);
    sc_error_set(err, "%s: not a regular file", path);
    return NULL;
  }
  if (st.st_size > kMaxFileBytes) {
    fclose(f);
    sc_error_set(err, "%s: %lld bytes; a URDF file may have at most %ld MiB",
                 path, (long long)st.st_size, kMaxFileBytes >> 20);
    return NULL;
  }
  size_t cap = (size_t)st.st_size + 1, len = 0;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    sc_error_set(err, "%s: out of memory", path);
    return NULL;
  }
  size_t got;
  while ((got = fread(buf + len, 1, cap - len, f)) > 0) {
    len += got;
    if (len == cap) break;
  }
  bool bad = ferror(f) || len == cap;
  fclose(f);
  if (bad) {
    free(buf);
    sc_error_set(err, "%s: cannot read the file", path);
    return NULL;
  }
  buf[len] = 0;
  // relative mesh paths start at the file's folder
  char *dir = malloc(strlen(path) + 2);
  if (!dir) {
    free(buf);
    sc_error_set(err, "%s: out of memory", path);
    return NULL;
  }
  strcpy(dir, path);
  char *slash = strrchr(dir, '/');
  if (slash == dir) slash[1] = 0;
  else if (slash) *slash = 0;
  else strcpy(dir, ".");
  scModel *m = load_set(buf, len, path, dir, opt, ov, n, err);
  free(buf);
  free(dir);
  return m;
}
