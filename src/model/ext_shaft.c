// sidcar:shaft: a half-shaft, SID on the twist about the line between two
// CV joint centres, one in each link (scShaft in model.h).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"
#include "sidcar/pose.h"

bool sc_ext_shaft(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name",   "link1", "point1",
                                      "link2",  "point2", NULL};
  char ctx[300] = "sidcar:shaft";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:shaft '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, sc_ext_sid_attrs)) return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->nshaft; ++i) {
    if (strcmp(m->shaft[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:shaft of that name "
                         "already exists (line %d)", ctx, m->shaft[i].line);
    }
  }
  scShaft *s = sc_ld_push(ld, &m->shaft, &m->nshaft, sizeof *s);
  if (!s) {
    free(name);
    return false;
  }
  s->name = name;
  s->line = e->line;
  s->params.curve = sc_curve_linear(0.0);
  if (!sc_ext_link(ld, e, ctx, "link1", true, &s->link1) ||
      !sc_ext_link(ld, e, ctx, "link2", false, &s->link2) ||
      !sc_ld_vector(ld, e, ctx, "point1", 3, true, s->point1) ||
      !sc_ld_vector(ld, e, ctx, "point2", 3, true, s->point2))
    return false;
  if (s->link1 == s->link2)
    return sc_ld_error(ld, e->line, "%s: 'link1' and 'link2' are the same "
                       "link", ctx);
  if (sc_ext_body(ld, s->link1) == sc_ext_body(ld, s->link2))
    return sc_ld_error(ld, e->line, "%s: links '%s' and '%s' are one rigid "
                       "body (fixed joints): the shaft cannot twist", ctx,
                       sc_ext_link_name(ld, s->link1),
                       sc_ext_link_name(ld, s->link2));
  // The joint centres at the zero configuration.
  scPose f1 = sc_pose_identity(), f2 = sc_pose_identity();
  memcpy(f1.p, s->point1, sizeof f1.p);
  memcpy(f2.p, s->point2, sizeof f2.p);
  scPose w1 = sc_ext_world(ld, s->link1, &f1);
  scPose w2 = sc_ext_world(ld, s->link2, &f2);
  double d[3] = {w2.p[0] - w1.p[0], w2.p[1] - w1.p[1], w2.p[2] - w1.p[2]};
  double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 1e-9))
    return sc_ld_error(ld, e->line, "%s: 'point1' and 'point2' coincide "
                       "(%.3g m apart at the zero configuration): the shaft "
                       "has no axis", ctx, len);
  return sc_ext_sid_block(ld, e, ctx, &s->params);
}

void sc_ext_shaft_describe(const scModel *m, FILE *out) {
  if (m->nshaft > 0) fprintf(out, "shafts          %d\n", m->nshaft);
  for (int i = 0; i < m->nshaft; ++i)
    fprintf(out, "  shaft '%s' from link '%s' to link '%s'\n",
            m->shaft[i].name,
            m->shaft[i].link1 < 0 ? "world" : m->link[m->shaft[i].link1].name,
            m->link[m->shaft[i].link2].name);
}
