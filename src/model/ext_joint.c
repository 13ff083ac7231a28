// The sidcar: elements about joints: sidcar:loop (a joint that closes a
// kinematic loop), sidcar:gear (two hinges geared together) and
// sidcar:drive (a joint moved by the run's excitation).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

static const unsigned kHinge =
    SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);

bool sc_ext_loop(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "type", "link1", "link2",
                                      "project", NULL};
  static const char *const kids[] = {"origin?", "axis?", NULL};
  static const char *const types[] = {"revolute", "spherical", "prismatic",
                                      "fixed", NULL};
  char ctx[300] = "sidcar:loop";
  const char *ln = sc_xml_attr(e, "name");
  if (ln) snprintf(ctx, sizeof ctx, "sidcar:loop '%.80s'", ln);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, kids))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->nloop; ++i) {
    if (strcmp(m->loop[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:loop of that name "
                         "already exists (line %d)", ctx, m->loop[i].line);
    }
  }
  scLoopJoint *L = sc_ld_push(ld, &m->loop, &m->nloop, sizeof *L);
  if (!L) {
    free(name);
    return false;
  }
  L->name = name;
  L->line = e->line;
  int type = 0;
  if (!sc_ld_choice(ld, e, ctx, "type", types, true, &type) ||
      !sc_ext_link(ld, e, ctx, "link1", true, &L->link1) ||
      !sc_ext_link(ld, e, ctx, "link2", false, &L->link2))
    return false;
  L->type = (scLoopType)type;
  static const char *const flags[] = {"false", "true", NULL};
  int project = 0;
  if (!sc_ld_choice(ld, e, ctx, "project", flags, false, &project))
    return false;
  L->project = project == 1;
  if (L->link1 == L->link2)
    return sc_ld_error(ld, e->line, "%s: link1 and link2 are the same link "
                       "'%s'", ctx, sc_ext_link_name(ld, L->link2));
  if (!sc_ld_origin(ld, sc_xml_child(e, "origin"), ctx, &L->frame1))
    return false;
  scPose w = sc_ext_world(ld, L->link1, &L->frame1);
  L->frame2 = sc_ext_in_link(ld, L->link2, &w);
  L->axis[0] = 1.0;
  const scXmlElem *axis = sc_xml_child(e, "axis");
  bool needs = L->type == SC_LOOP_REVOLUTE || L->type == SC_LOOP_PRISMATIC;
  if (!axis && needs)
    return sc_ld_error(ld, e->line, "%s: a %s loop needs <axis xyz=\"...\"/>",
                       ctx, types[type]);
  if (axis) {
    char sub[400];
    snprintf(sub, sizeof sub, "%s: <axis>", ctx);
    static const char *const aattrs[] = {"xyz", NULL};
    if (!sc_ld_known_attrs(ld, axis, sub, aattrs, NULL) ||
        !sc_ld_known_children(ld, axis, sub, NULL) ||
        !sc_ld_axis(ld, axis, sub, "xyz", true, L->axis))
      return false;
  }
  if (sc_ext_body(ld, L->link1) == sc_ext_body(ld, L->link2))
    return sc_ld_warn(ld, e->line, true, "%s: '%s' and '%s' are in the same "
                      "rigid body; a loop joint between them constrains "
                      "nothing and a run cannot build it", ctx,
                      sc_ext_link_name(ld, L->link1),
                      sc_ext_link_name(ld, L->link2));
  return true;
}

bool sc_ext_gear(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "joint1", "joint2", "ratio",
                                      "backlash", "select", NULL};
  char ctx[300] = "sidcar:gear";
  const char *gn = sc_xml_attr(e, "name");
  if (gn) snprintf(ctx, sizeof ctx, "sidcar:gear '%.80s'", gn);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->ngear; ++i) {
    if (strcmp(m->gear[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:gear of that name "
                         "already exists (line %d)", ctx, m->gear[i].line);
    }
  }
  scGear *g = sc_ld_push(ld, &m->gear, &m->ngear, sizeof *g);
  if (!g) {
    free(name);
    return false;
  }
  g->name = name;
  g->line = e->line;
  if (!sc_ext_joint(ld, e, ctx, "joint1", kHinge, "revolute or continuous",
                    &g->joint1) ||
      !sc_ext_joint(ld, e, ctx, "joint2", kHinge, "revolute or continuous",
                    &g->joint2))
    return false;
  if (g->joint1 == g->joint2)
    return sc_ld_error(ld, e->line, "%s: joint1 and joint2 are the same "
                       "joint '%s'", ctx, m->joint[g->joint1].name);
  if (!sc_ld_number(ld, e, ctx, "ratio", true, &g->ratio) ||
      !sc_ld_number(ld, e, ctx, "backlash", false, &g->backlash))
    return false;
  if (g->ratio == 0.0)
    return sc_ld_error(ld, e->line, "%s: 'ratio' must not be 0", ctx);
  // ODE's transmission puts the mesh's pitch radii at dist / (1 + |ratio|)
  // and |ratio| times that: beyond 1e16 one of them rounds to 0 and ODE
  // asserts. No gear pair is near; chain meshes for a larger reduction.
  if (!(fabs(g->ratio) >= 1e-4 && fabs(g->ratio) <= 1e4))
    return sc_ld_error(ld, e->line, "%s: 'ratio' must be within 1e-4 .. "
                       "1e4 in magnitude (got %g)", ctx, g->ratio);
  if (!(g->backlash >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'backlash' must be >= 0 (got %g "
                       "rad)", ctx, g->backlash);
  double sel = 0.0;
  if (!sc_ld_number(ld, e, ctx, "select", false, &sel)) return false;
  if (sc_xml_attr(e, "select") && (!(sel >= 1.0 && sel <= 1000.0) ||
                                   sel != floor(sel)))
    return sc_ld_error(ld, e->line, "%s: 'select' must be a whole number "
                       "from 1 to 1000 (the gear; got %g)", ctx, sel);
  g->select = (int)sel;
  return true;
}

bool sc_ext_drive(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"joint", "name", NULL};
  char ctx[300] = "sidcar:drive";
  const char *jn = sc_xml_attr(e, "joint");
  if (jn) snprintf(ctx, sizeof ctx, "joint '%.80s': sidcar:drive", jn);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  int j = -1;
  if (!sc_ext_joint(ld, e, ctx, "joint",
                    kHinge | SC_TYPE_BIT(SC_JOINT_PRISMATIC),
                    "revolute, continuous or prismatic", &j))
    return false;
  for (int i = 0; i < m->ndrive; ++i)
    if (m->drive[i].joint == j)
      return sc_ld_error(ld, e->line, "%s: the joint already has a "
                         "sidcar:drive (line %d)", ctx, m->drive[i].line);
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, jn, &name)) return false;
  for (int i = 0; i < m->ndrive; ++i) {
    if (strcmp(m->drive[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:drive named '%.80s' "
                         "already exists (line %d)", ctx, m->drive[i].name,
                         m->drive[i].line);
    }
  }
  scDrive *d = sc_ld_push(ld, &m->drive, &m->ndrive, sizeof *d);
  if (!d) {
    free(name);
    return false;
  }
  d->name = name;
  d->line = e->line;
  d->joint = j;
  return true;
}

void sc_ext_loop_describe(const scModel *m, FILE *out) {
  static const char *const loops[] = {"revolute", "spherical", "prismatic",
                                      "fixed"};
  fprintf(out, "loops           %d\n", m->nloop);
  for (int i = 0; i < m->nloop; ++i) {
    const scLoopJoint *l = &m->loop[i];
    fprintf(out, "  loop '%s' (%s) between '%s' and '%s'%s\n", l->name,
            loops[l->type % 4], l->link1 < 0 ? "world" : m->link[l->link1].name,
            l->link2 < 0 ? "world" : m->link[l->link2].name,
            l->project ? ", projected" : "");
  }
}

void sc_ext_gear_describe(const scModel *m, FILE *out) {
  fprintf(out, "gears           %d\n", m->ngear);
  for (int i = 0; i < m->ngear; ++i)
    fprintf(out, "  gear '%s': '%s' -> '%s', ratio %g, backlash %g rad\n",
            m->gear[i].name, m->joint[m->gear[i].joint1].name,
            m->joint[m->gear[i].joint2].name, m->gear[i].ratio,
            m->gear[i].backlash);
}

void sc_ext_drive_describe(const scModel *m, FILE *out) {
  fprintf(out, "drives          %d\n", m->ndrive);
  for (int i = 0; i < m->ndrive; ++i)
    fprintf(out, "  drive '%s' on joint '%s'\n", m->drive[i].name,
            m->joint[m->drive[i].joint].name);
}
