// Standard URDF, checked element by element before urdfdom sees it: what
// urdfdom rejects gets a message with the file, the line and the element;
// what urdfdom accepts but a simulation can't use (NaN, negative mass, an
// impossible inertia, a zero axis) is rejected too. Rules in
// docs/urdf-extensions.md ("What the loader checks").
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "loader.h"
#include "inertia.h"
#include "sidcar/pose.h"

// Relative tolerance of the inertia checks, against the trace.
static const double kInertiaTol = 1e-6;

// --- <robot>, xacro ------------------------------------------------------------

static bool check_version(scLoader *ld, const scXmlElem *robot) {
  const char *v = sc_xml_attr(robot, "version");
  if (!v) return true;
  const char *p = v;
  long major = 0, minor = 0;
  int nd = 0;
  // Digits beyond the sixth are counted, not accumulated (no overflow: the
  // form check below rejects them anyway).
  for (; *p >= '0' && *p <= '9'; ++p, ++nd)
    if (nd < 6) major = major * 10 + (*p - '0');
  bool ok = nd > 0 && nd < 6 && *p == '.';
  if (ok) {
    ++p;
    nd = 0;
    for (; *p >= '0' && *p <= '9'; ++p, ++nd)
      if (nd < 6) minor = minor * 10 + (*p - '0');
    ok = nd > 0 && nd < 6 && *p == 0;
  }
  if (!ok)
    return sc_ld_error(ld, robot->line, "<robot> 'version': '%.40s' is not "
                       "of the form 'x.y'", v);
  if (major != 1 || minor != 0)
    return sc_ld_error(ld, robot->line, "<robot> 'version': '%.40s' is not "
                       "supported (only URDF version 1.0)", v);
  return true;
}

// Unexpanded xacro anywhere: "$(...)" or "${...}" in an attribute, or a
// xacro: element. sidcar: elements below the top level.
static bool check_tree_words(scLoader *ld, const scXmlElem *e) {
  if (strncmp(e->name, "xacro:", 6) == 0)
    return sc_ld_error(ld, e->line, "<%.60s>: this is a xacro file, not "
                       "URDF (expand it first: xacro FILE > FILE.urdf)",
                       e->name);
  if (strncmp(e->name, "sidcar:", 7) == 0 && e->parent != ld->robot)
    return sc_ld_error(ld, e->line, "<%.60s> must be a direct child of "
                       "<robot>", e->name);
  for (int i = 0; i < e->nattr; ++i) {
    const char *v = e->attr[i].value;
    const char *x = strstr(v, "$(");
    if (!x) x = strstr(v, "${");
    if (x)
      return sc_ld_error(ld, e->line, "<%.60s> '%.60s': unexpanded xacro "
                         "expression '%.60s' (expand the file with xacro "
                         "first)", e->name, e->attr[i].name, x);
  }
  for (int i = 0; i < e->nchild; ++i)
    if (!check_tree_words(ld, e->child[i])) return false;
  return true;
}

// --- materials ---------------------------------------------------------------------

static int find_material(const scLoader *ld, const char *name) {
  for (int i = 0; i < ld->nmat; ++i)
    if (strcmp(ld->mat[i].name, name) == 0) return i;
  return -1;
}

// <color rgba="r g b a">, each in [0, 1].
static bool check_color(scLoader *ld, const scXmlElem *color, const char *ctx,
                        double rgba[4]) {
  char sub[400];
  snprintf(sub, sizeof sub, "%s: <color>", ctx);
  if (!sc_ld_vector(ld, color, sub, "rgba", 4, true, rgba)) return false;
  for (int i = 0; i < 4; ++i)
    if (rgba[i] < 0.0 || rgba[i] > 1.0)
      return sc_ld_error(ld, color->line, "%s: 'rgba': component %d (%g) is "
                         "outside [0, 1]", sub, i + 1, rgba[i]);
  return true;
}

static bool add_material(scLoader *ld, const char *name, const double *rgba,
                         int line) {
  scMaterialDef *d = sc_ld_push(ld, &ld->mat, &ld->nmat, sizeof *d);
  if (!d) return false;
  d->name = name;
  d->has_color = rgba != NULL;
  if (rgba) memcpy(d->rgba, rgba, sizeof d->rgba);
  d->line = line;
  return true;
}

static bool check_global_material(scLoader *ld, const scXmlElem *e) {
  const char *name = sc_xml_attr(e, "name");
  if (!name)
    return sc_ld_error(ld, e->line, "<material> without a 'name'");
  char ctx[200];
  snprintf(ctx, sizeof ctx, "material '%.80s'", name);
  int prev = find_material(ld, name);
  if (prev >= 0)
    return sc_ld_error(ld, e->line, "%s is defined twice (first at line %d);"
                       " urdfdom rejects a file with duplicate materials",
                       ctx, ld->mat[prev].line);
  const scXmlElem *color = sc_xml_child(e, "color");
  double rgba[4];
  if (color && !check_color(ld, color, ctx, rgba)) return false;
  const scXmlElem *tex = sc_xml_child(e, "texture");
  if (!color && !(tex && sc_xml_attr(tex, "filename")) &&
      !sc_ld_warn(ld, e->line, false, "%s has neither <color> nor <texture>;"
                  " it is drawn in the default colour", ctx))
    return false;
  return add_material(ld, name, color ? rgba : NULL, e->line);
}

// --- links ---------------------------------------------------------------------------

static bool check_inertial(scLoader *ld, const scXmlElem *e, const char *ctx) {
  char sub[400];
  snprintf(sub, sizeof sub, "%s: <inertial>", ctx);
  // urdfdom reads the first of each; a second one is a mistake
  for (int i = 0; i < 3; ++i) {
    const char *n = i == 0 ? "origin" : i == 1 ? "mass" : "inertia";
    const scXmlElem *first = sc_xml_child(e, n);
    if (first && sc_xml_next(e, first, n))
      return sc_ld_error(ld, sc_xml_next(e, first, n)->line,
                         "%s: more than one <%s>", sub, n);
  }
  scPose pose;
  if (!sc_ld_origin(ld, sc_xml_child(e, "origin"), sub, &pose)) return false;
  const scXmlElem *mass = sc_xml_child(e, "mass");
  if (!mass) return sc_ld_error(ld, e->line, "%s has no <mass>", sub);
  snprintf(sub, sizeof sub, "%s: <mass>", ctx);
  double m = 0.0;
  if (!sc_ld_number(ld, mass, sub, "value", true, &m)) return false;
  if (m < 0.0)
    return sc_ld_error(ld, mass->line, "%s: 'value' must be >= 0 (got %g "
                       "kg)", sub, m);
  const scXmlElem *in = sc_xml_child(e, "inertia");
  if (!in)
    return sc_ld_error(ld, e->line, "%s: <inertial> has no <inertia>", ctx);
  snprintf(sub, sizeof sub, "%s: <inertia>", ctx);
  static const char *const names[6] = {"ixx", "ixy", "ixz",
                                       "iyy", "iyz", "izz"};
  double a[6];
  for (int i = 0; i < 6; ++i)
    if (!sc_ld_number(ld, in, sub, names[i], true, &a[i])) return false;
  double ev[3];
  sc_sym3_eigenvalues(a, ev);
  double tol = kInertiaTol * (fabs(a[0]) + fabs(a[3]) + fabs(a[5]));
  if (ev[0] < -tol)
    return sc_ld_error(ld, in->line, "%s is not positive semidefinite: "
                       "principal moments %g, %g, %g kg m^2", sub, ev[0],
                       ev[1], ev[2]);
  if (ev[0] + ev[1] < ev[2] - tol)
    return sc_ld_error(ld, in->line, "%s violates the triangle inequality: "
                       "principal moments %g + %g < %g kg m^2 (no body has "
                       "these)", sub, ev[0], ev[1], ev[2]);
  return true;
}

// A shape's required attribute is missing: urdfdom drops a <visual> that
// has one (a warning), and a <collision> is an error.
static bool dropped(scLoader *ld, int kind, int line, const char *ctx,
                    const char *what, bool *kept) {
  if (kind == SC_COLLISION)
    return sc_ld_error(ld, line, "%s: %s", ctx, what);
  *kept = false;
  return sc_ld_warn(ld, line, false, "%s: %s; urdfdom drops this visual, and "
                    "it is not drawn", ctx, what);
}

static bool positive(scLoader *ld, const scXmlElem *e, const char *ctx,
                     const char *attr, double v) {
  if (v > 0.0) return true;
  return sc_ld_error(ld, e->line, "%s: '%s' must be > 0 (got %g m)", ctx,
                     attr, v);
}

static bool check_shape(scLoader *ld, int kind, const scXmlElem *shape,
                        const char *ctx, bool *kept) {
  char sub[400];
  snprintf(sub, sizeof sub, "%.300s: <%.60s>", ctx, shape->name);
  const char *n = shape->name;
  if (strcmp(n, "box") == 0) {
    if (!sc_xml_attr(shape, "size"))
      return dropped(ld, kind, shape->line, sub, "missing attribute 'size'",
                     kept);
    double s[3];
    if (!sc_ld_vector(ld, shape, sub, "size", 3, true, s)) return false;
    for (int i = 0; i < 3; ++i)
      if (!(s[i] > 0.0))
        return sc_ld_error(ld, shape->line, "%s: 'size' must be > 0 in "
                           "every direction (got %g %g %g m)", sub, s[0],
                           s[1], s[2]);
    return true;
  }
  if (strcmp(n, "cylinder") == 0 || strcmp(n, "sphere") == 0) {
    bool cyl = n[0] == 'c';
    if (!sc_xml_attr(shape, "radius") ||
        (cyl && !sc_xml_attr(shape, "length")))
      return dropped(ld, kind, shape->line, sub,
                     !sc_xml_attr(shape, "radius")
                         ? "missing attribute 'radius'"
                         : "missing attribute 'length'",
                     kept);
    double r = 0.0, l = 1.0;
    if (!sc_ld_number(ld, shape, sub, "radius", true, &r) ||
        (cyl && !sc_ld_number(ld, shape, sub, "length", true, &l)))
      return false;
    return positive(ld, shape, sub, "radius", r) &&
           (!cyl || positive(ld, shape, sub, "length", l));
  }
  if (strcmp(n, "mesh") == 0) {
    const char *f = sc_xml_attr(shape, "filename");
    if (!f)
      return dropped(ld, kind, shape->line, sub,
                     "missing attribute 'filename'", kept);
    if (!*f)
      return sc_ld_error(ld, shape->line, "%s: 'filename' is empty", sub);
    double s[3] = {1, 1, 1};
    if (!sc_ld_vector(ld, shape, sub, "scale", 3, false, s)) return false;
    for (int i = 0; i < 3; ++i)
      if (s[i] == 0.0)
        return sc_ld_error(ld, shape->line, "%s: 'scale' must not be 0 in "
                           "any direction (got %g %g %g)", sub, s[0], s[1],
                           s[2]);
    return true;
  }
  char what[120];
  snprintf(what, sizeof what, "unknown geometry <%.60s> (known: box, "
           "cylinder, sphere, mesh)", n);
  return dropped(ld, kind, shape->line, ctx, what, kept);
}

static bool check_geom(scLoader *ld, int kind, const scXmlElem *e,
                       const char *link_ctx, int doc_link) {
  const char *tag = kind == SC_VISUAL ? "visual" : "collision";
  char ctx[300];
  const char *gname = sc_xml_attr(e, "name");
  if (gname)
    snprintf(ctx, sizeof ctx, "%s: <%s name='%.60s'>", link_ctx, tag, gname);
  else
    snprintf(ctx, sizeof ctx, "%s: <%s>", link_ctx, tag);
  const scXmlElem *origin = sc_xml_child(e, "origin");
  if (origin && sc_xml_next(e, origin, "origin"))
    return sc_ld_error(ld, sc_xml_next(e, origin, "origin")->line,
                       "%s: more than one <origin>", ctx);
  scPose pose;
  if (!sc_ld_origin(ld, origin, ctx, &pose)) return false;
  bool kept = true;
  const scXmlElem *g = sc_xml_child(e, "geometry");
  if (!g) {
    if (!dropped(ld, kind, e->line, ctx, "no <geometry>", &kept))
      return false;
  } else if (g->nchild == 0) {
    if (!dropped(ld, kind, g->line, ctx, "<geometry> is empty", &kept))
      return false;
  } else {
    // urdfdom reads the first element only
    for (int i = 1; i < g->nchild; ++i) {
      const char *n = g->child[i]->name;
      if (strcmp(n, "box") == 0 || strcmp(n, "cylinder") == 0 ||
          strcmp(n, "sphere") == 0 || strcmp(n, "mesh") == 0)
        return sc_ld_error(ld, g->child[i]->line, "%s: <geometry> has more "
                           "than one shape", ctx);
      if (!sc_ld_warn(ld, g->child[i]->line, false, "%s: <%.60s> inside "
                      "<geometry> is ignored (urdfdom reads only the shape "
                      "there)", ctx, n))
        return false;
    }
    if (!check_shape(ld, kind, g->child[0], ctx, &kept)) return false;
  }
  const scXmlElem *mat = kind == SC_VISUAL ? sc_xml_child(e, "material")
                                           : NULL;
  if (mat) {
    const char *mname = sc_xml_attr(mat, "name");
    const scXmlElem *color = sc_xml_child(mat, "color");
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <material>", ctx);
    double rgba[4];
    if (color && !check_color(ld, color, sub, rgba)) return false;
    if (!mname) {
      if (kept && !dropped(ld, kind, mat->line, sub, "missing attribute "
                           "'name'", &kept))
        return false;
    } else if (color && find_material(ld, mname) < 0 &&
               !add_material(ld, mname, rgba, mat->line)) {
      return false;
    }
  }
  if (!kept) return true;
  const scXmlElem **k = sc_ld_push(ld, &ld->kept[kind], &ld->nkept[kind],
                                   sizeof *k);
  if (!k) return false;
  *k = e;
  ld->kept_count[kind][doc_link]++;
  return true;
}

static bool check_link(scLoader *ld, const scXmlElem *e, int doc_link) {
  const char *name = sc_xml_attr(e, "name");
  if (!name || !*name)
    return sc_ld_error(ld, e->line, "<link> without a name");
  char ctx[200];
  snprintf(ctx, sizeof ctx, "link '%.80s'", name);
  const scXmlElem *in = sc_xml_child(e, "inertial");
  if (in && sc_xml_next(e, in, "inertial"))
    return sc_ld_error(ld, sc_xml_next(e, in, "inertial")->line,
                       "%s: more than one <inertial>", ctx);
  if (in && !check_inertial(ld, in, ctx)) return false;
  for (int kind = 0; kind < 2; ++kind) {
    ld->kept_first[kind][doc_link] = ld->nkept[kind];
    const char *tag = kind == SC_VISUAL ? "visual" : "collision";
    for (const scXmlElem *g = sc_xml_child(e, tag); g;
         g = sc_xml_next(e, g, tag))
      if (!check_geom(ld, kind, g, ctx, doc_link)) return false;
  }
  return true;
}

// --- joints --------------------------------------------------------------------------

static bool check_limit(scLoader *ld, const scXmlElem *lim, const char *ctx,
                        int type) {
  char sub[400];
  snprintf(sub, sizeof sub, "%s: <limit>", ctx);
  double lo = 0.0, hi = 0.0, effort = 0.0, vel = 0.0;
  if (!sc_ld_number(ld, lim, sub, "lower", false, &lo) ||
      !sc_ld_number(ld, lim, sub, "upper", false, &hi) ||
      !sc_ld_number(ld, lim, sub, "effort", true, &effort) ||
      !sc_ld_number(ld, lim, sub, "velocity", true, &vel))
    return false;
  if (effort < 0.0)
    return sc_ld_error(ld, lim->line, "%s: 'effort' must be >= 0 (got %g)",
                       sub, effort);
  if (vel < 0.0)
    return sc_ld_error(ld, lim->line, "%s: 'velocity' must be >= 0 (got %g)",
                       sub, vel);
  if ((type == SC_JOINT_REVOLUTE || type == SC_JOINT_PRISMATIC) && lo > hi)
    return sc_ld_error(ld, lim->line, "%s: 'lower' (%g) is greater than "
                       "'upper' (%g)", sub, lo, hi);
  return true;
}

static bool first_only(scLoader *ld, const scXmlElem *e, const char *ctx,
                       const char *const *tags) {
  for (int i = 0; tags[i]; ++i) {
    const scXmlElem *f = sc_xml_child(e, tags[i]);
    if (f && sc_xml_next(e, f, tags[i]))
      return sc_ld_error(ld, sc_xml_next(e, f, tags[i])->line,
                         "%s: more than one <%s>", ctx, tags[i]);
  }
  return true;
}

static bool check_joint(scLoader *ld, const scXmlElem *e) {
  const char *name = sc_xml_attr(e, "name");
  if (!name || !*name)
    return sc_ld_error(ld, e->line, "<joint> without a name");
  char ctx[200];
  snprintf(ctx, sizeof ctx, "joint '%.80s'", name);
  static const char *const once[] = {"origin", "parent", "child", "axis",
                                     "limit", "dynamics", "mimic",
                                     "safety_controller", "calibration",
                                     NULL};
  if (!first_only(ld, e, ctx, once)) return false;
  static const char *const types[] = {"fixed", "revolute", "continuous",
                                      "prismatic", "floating", "planar",
                                      NULL};
  int type = -1;
  if (!sc_xml_attr(e, "type"))
    return sc_ld_error(ld, e->line, "%s: missing attribute 'type'", ctx);
  const char *t = sc_xml_attr(e, "type");
  for (int i = 0; types[i]; ++i)
    if (strcmp(t, types[i]) == 0) type = i;
  if (type < 0)
    return sc_ld_error(ld, e->line, "%s: unknown type '%.40s' (known: "
                       "revolute, continuous, prismatic, fixed, floating, "
                       "planar)", ctx, t);
  scPose pose;
  if (!sc_ld_origin(ld, sc_xml_child(e, "origin"), ctx, &pose)) return false;
  static const char *const ends[2] = {"parent", "child"};
  for (int i = 0; i < 2; ++i) {
    const scXmlElem *p = sc_xml_child(e, ends[i]);
    if (!p)
      return sc_ld_error(ld, e->line, "%s: missing <%s link=\"...\"/>", ctx,
                         ends[i]);
    if (!sc_xml_attr(p, "link") || !*sc_xml_attr(p, "link"))
      return sc_ld_error(ld, p->line, "%s: <%s> without a 'link'", ctx,
                         ends[i]);
  }
  const scXmlElem *axis = sc_xml_child(e, "axis");
  if (axis && type != SC_JOINT_FIXED && type != SC_JOINT_FLOATING) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <axis>", ctx);
    double a[3];
    if (!sc_ld_axis(ld, axis, sub, "xyz", false, a)) return false;
  }
  const scXmlElem *lim = sc_xml_child(e, "limit");
  if (lim && !check_limit(ld, lim, ctx, type)) return false;
  if (!lim && (type == SC_JOINT_REVOLUTE || type == SC_JOINT_PRISMATIC))
    return sc_ld_error(ld, e->line, "%s: a %s joint needs <limit lower upper"
                       " effort velocity> (urdfdom rejects it without; a "
                       "hinge without limits is 'continuous')", ctx, t);
  const scXmlElem *dyn = sc_xml_child(e, "dynamics");
  if (dyn) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <dynamics>", ctx);
    double d = 0.0, f = 0.0;
    if (!sc_xml_attr(dyn, "damping") && !sc_xml_attr(dyn, "friction"))
      return sc_ld_error(ld, dyn->line, "%s needs 'damping' or 'friction' "
                         "(urdfdom rejects an empty one)", sub);
    if (!sc_ld_number(ld, dyn, sub, "damping", false, &d) ||
        !sc_ld_number(ld, dyn, sub, "friction", false, &f))
      return false;
    if (d < 0.0 || f < 0.0)
      return sc_ld_error(ld, dyn->line, "%s: '%s' must be >= 0 (got %g)", sub,
                         d < 0.0 ? "damping" : "friction", d < 0.0 ? d : f);
  }
  const scXmlElem *safe = sc_xml_child(e, "safety_controller");
  if (safe) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <safety_controller>", ctx);
    double v = 0.0;
    static const char *const opt[] = {"soft_lower_limit", "soft_upper_limit",
                                      "k_position", NULL};
    if (!sc_ld_number(ld, safe, sub, "k_velocity", true, &v)) return false;
    for (int i = 0; opt[i]; ++i)
      if (!sc_ld_number(ld, safe, sub, opt[i], false, &v)) return false;
  }
  const scXmlElem *cal = sc_xml_child(e, "calibration");
  if (cal) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <calibration>", ctx);
    double v = 0.0;
    if (!sc_ld_number(ld, cal, sub, "rising", false, &v) ||
        !sc_ld_number(ld, cal, sub, "falling", false, &v))
      return false;
  }
  const scXmlElem *mimic = sc_xml_child(e, "mimic");
  if (mimic) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <mimic>", ctx);
    double v = 0.0;
    if (!sc_xml_attr(mimic, "joint"))
      return sc_ld_error(ld, mimic->line, "%s: missing attribute 'joint'",
                         sub);
    if (!sc_ld_number(ld, mimic, sub, "multiplier", false, &v) ||
        !sc_ld_number(ld, mimic, sub, "offset", false, &v))
      return false;
  }
  return true;
}

// --- the whole file ------------------------------------------------------------------

bool sc_urdf_check(scLoader *ld) {
  ld->syntax = SC_SYNTAX_URDF;
  const scXmlElem *doc = ld->doc;
  ld->robot = sc_xml_child(doc, "robot");
  if (!ld->robot) {
    if (doc->nchild > 0)
      return sc_ld_error(ld, doc->child[0]->line, "the top element is "
                         "<%.60s>; a URDF file has <robot>",
                         doc->child[0]->name);
    return sc_ld_error(ld, 1, "no <robot> element");
  }
  const scXmlElem *robot = ld->robot;
  if (!sc_xml_attr(robot, "name"))
    return sc_ld_error(ld, robot->line, "<robot> without a 'name'");
  if (!check_version(ld, robot)) return false;
  if (!check_tree_words(ld, robot)) return false;
  int nlink = sc_xml_count(robot, "link");
  if (nlink == 0)
    return sc_ld_error(ld, robot->line, "robot '%.80s' has no <link>",
                       sc_xml_attr(robot, "name"));
  for (int kind = 0; kind < 2; ++kind) {
    ld->kept_first[kind] = calloc((size_t)nlink, sizeof(int));
    ld->kept_count[kind] = calloc((size_t)nlink, sizeof(int));
    if (!ld->kept_first[kind] || !ld->kept_count[kind]) return sc_ld_oom(ld);
  }
  // robot-level materials first: visuals may use them before they appear
  for (int i = 0; i < robot->nchild; ++i)
    if (strcmp(robot->child[i]->name, "material") == 0 &&
        !check_global_material(ld, robot->child[i]))
      return false;
  int doc_link = 0;
  for (int i = 0; i < robot->nchild; ++i) {
    const scXmlElem *c = robot->child[i];
    if (strcmp(c->name, "link") == 0) {
      if (!check_link(ld, c, doc_link++)) return false;
    } else if (strcmp(c->name, "joint") == 0) {
      if (!check_joint(ld, c)) return false;
    }
  }
  return true;
}
