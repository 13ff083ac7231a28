// Visuals and collisions after urdfdom read them: source lines, colours
// from the materials, mesh files found on disk (or a diagnostic).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include "loader.h"

// The colour of a visual without a material, and of every collision.
static const double kDefaultRgba[4] = {0.8, 0.8, 0.8, 1.0};

static bool is_file(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static char *join(const char *a, const char *b, const char *c) {
  size_t n = strlen(a) + strlen(b) + (c ? strlen(c) + 1 : 0) + 2;
  char *p = malloc(n);
  if (!p) return NULL;
  if (c)
    snprintf(p, n, "%s/%s/%s", a, b, c);
  else
    snprintf(p, n, "%s/%s", a, b);
  return p;
}

static char *existing(char *path, const char **why, const char *missing) {
  if (path && is_file(path)) return path;
  free(path);
  *why = path ? missing : "out of memory";
  return NULL;
}

char *sc_mesh_resolve(const scLoader *ld, const char *uri, const char **why) {
  if (strncmp(uri, "package://", 10) == 0) {
    const char *pkg = uri + 10, *slash = strchr(pkg, '/');
    if (!slash || slash == pkg || !slash[1]) {
      *why = "not of the form package://NAME/PATH";
      return NULL;
    }
    const char *dirs = ld->package_path;
    if (!dirs || !*dirs) {
      *why = "no package path (give --package-path DIRS or set "
             "ROS_PACKAGE_PATH)";
      return NULL;
    }
    size_t plen = (size_t)(slash - pkg);
    char name[256];
    if (plen >= sizeof name) {
      *why = "package name too long";
      return NULL;
    }
    memcpy(name, pkg, plen);
    name[plen] = 0;
    *why = "package not found in the package path";
    for (const char *d = dirs; *d;) {
      const char *colon = strchr(d, ':');
      size_t dlen = colon ? (size_t)(colon - d) : strlen(d);
      if (dlen > 0 && dlen < 4096) {
        char dir[4096];
        memcpy(dir, d, dlen);
        dir[dlen] = 0;
        char *pkgdir = join(dir, name, NULL);
        struct stat st;
        if (pkgdir && stat(pkgdir, &st) == 0 && S_ISDIR(st.st_mode))
          *why = "no such file in the package";
        free(pkgdir);
        char *path = join(dir, name, slash + 1);
        if (path && is_file(path)) return path;
        free(path);
      }
      if (!colon) break;
      d = colon + 1;
    }
    return NULL;
  }
  const char *path = uri;
  if (strncmp(uri, "file://", 7) == 0) {
    path = uri + 7;
  } else {
    const char *colon = strstr(uri, "://");
    if (colon) {
      *why = "unsupported URI scheme (use package://, file:// or a path)";
      return NULL;
    }
  }
  if (!*path) {
    *why = "empty path";
    return NULL;
  }
  if (path[0] == '/')
    return existing(sc_ld_strdup((scLoader *)ld, path), why, "no such file");
  return existing(join(ld->base_dir, path, NULL), why,
                  "no such file (relative paths start at the URDF's folder)");
}

// The colour of the <visual> element e, as urdfdom resolves it: a material
// of that name defined at robot level (else its first inline definition)
// wins over the visual's own <color>.
static bool visual_color(scLoader *ld, const scXmlElem *e, const char *ctx,
                         double rgba[4]) {
  memcpy(rgba, kDefaultRgba, sizeof kDefaultRgba);
  const scXmlElem *mat = sc_xml_child(e, "material");
  if (!mat) return true;
  const char *name = sc_xml_attr(mat, "name");
  for (int i = 0; name && i < ld->nmat; ++i) {
    if (strcmp(ld->mat[i].name, name) == 0) {
      if (ld->mat[i].has_color) memcpy(rgba, ld->mat[i].rgba, 4 * sizeof *rgba);
      return true;
    }
  }
  const scXmlElem *color = sc_xml_child(mat, "color");
  if (color) return sc_ld_vector(ld, color, ctx, "rgba", 4, true, rgba);
  return sc_ld_warn(ld, mat->line, false, "%s: material '%.80s' is not "
                    "defined; drawn in the default colour", ctx,
                    name ? name : "");
}

bool sc_geom_finish(scLoader *ld) {
  scModel *m = ld->m;
  ld->syntax = SC_SYNTAX_URDF;
  for (int i = 0; i < m->nlink; ++i) {
    scLink *L = &m->link[i];
    for (int kind = 0; kind < 2; ++kind) {
      bool vis = kind == SC_VISUAL;
      int first = vis ? L->visual_first : L->collision_first;
      int count = vis ? L->visual_count : L->collision_count;
      scGeom *g = (vis ? m->visual : m->collision) + first;
      bool matched = count == ld->kept_count[kind][i];
      const char *tag = vis ? "visual" : "collision";
      if (!matched &&
          !sc_ld_warn(ld, L->line, false, "link '%s': urdfdom keeps %d "
                      "<%s> elements, sidcar expected %d; their lines and "
                      "colours may be off", L->name, count, tag,
                      ld->kept_count[kind][i]))
        return false;
      for (int k = 0; k < count; ++k) {
        const scXmlElem *e =
            matched ? ld->kept[kind][ld->kept_first[kind][i] + k] : NULL;
        g[k].line = e ? e->line : L->line;
        char ctx[300];
        snprintf(ctx, sizeof ctx, "link '%.80s': <%s>", L->name, tag);
        memcpy(g[k].rgba, kDefaultRgba, sizeof kDefaultRgba);
        if (vis && e && !visual_color(ld, e, ctx, g[k].rgba)) return false;
        if (g[k].type != SC_GEOM_MESH) continue;
        const char *why = "";
        g[k].mesh_path = sc_mesh_resolve(ld, g[k].mesh_uri, &why);
        if (!g[k].mesh_path &&
            !sc_ld_warn(ld, g[k].line, !vis, "%s: mesh '%.200s' not found: "
                        "%s; %s", ctx, g[k].mesh_uri, why,
                        vis ? "it is not drawn"
                            : "a run needs its collision shapes"))
          return false;
      }
    }
  }
  return true;
}
