// sidcar:bushing: a 6-DOF SID element between two links (or a link and
// the world) at a frame given in link1; its <channel> elements together
// cover x y z rx ry rz exactly once.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

static const char *const kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};

// Reads the axis list of one channel into mask (bit per axis), checking
// against the axes already covered (line of the channel covering each).
static bool channel_axes(scLoader *ld, const scXmlElem *c, const char *ctx,
                         const int covered[6], unsigned *mask) {
  const char *v = sc_xml_attr(c, "axis");
  if (!v)
    return sc_ld_error(ld, c->line, "%s: missing attribute 'axis' (a subset "
                       "of: x y z rx ry rz)", ctx);
  *mask = 0;
  const char *p = v;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (!*p) break;
    const char *q = p;
    while (*q && *q != ' ' && *q != '\t' && *q != '\n' && *q != '\r') ++q;
    int a = -1;
    for (int i = 0; i < 6; ++i)
      if (strlen(kAxes[i]) == (size_t)(q - p) &&
          strncmp(p, kAxes[i], (size_t)(q - p)) == 0)
        a = i;
    if (a < 0)
      return sc_ld_error(ld, c->line, "%s: 'axis': unknown axis '%.*s' "
                         "(known: x y z rx ry rz)", ctx,
                         (int)(q - p > 40 ? 40 : q - p), p);
    if (*mask & (1u << a))
      return sc_ld_error(ld, c->line, "%s: 'axis': '%s' is given twice", ctx,
                         kAxes[a]);
    if (covered[a])
      return sc_ld_error(ld, c->line, "%s: 'axis': '%s' is already covered "
                         "by the <channel> at line %d (each axis exactly "
                         "once)", ctx, kAxes[a], covered[a]);
    *mask |= 1u << a;
    p = q;
  }
  if (!*mask)
    return sc_ld_error(ld, c->line, "%s: 'axis' is empty (a subset of: x y "
                       "z rx ry rz)", ctx);
  return true;
}

bool sc_ext_bushing(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "link1", "link2", NULL};
  static const char *const kids[] = {"origin?", "channel", NULL};
  char ctx[300] = "sidcar:bushing";
  const char *bn = sc_xml_attr(e, "name");
  if (bn) snprintf(ctx, sizeof ctx, "sidcar:bushing '%.80s'", bn);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, kids))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->nbushing; ++i) {
    if (strcmp(m->bushing[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:bushing of that name "
                         "already exists (line %d)", ctx, m->bushing[i].line);
    }
  }
  scBushing *b = sc_ld_push(ld, &m->bushing, &m->nbushing, sizeof *b);
  if (!b) {
    free(name);
    return false;
  }
  b->name = name;
  b->line = e->line;
  for (int i = 0; i < 6; ++i) b->channel[i].curve = sc_curve_linear(0.0);
  if (!sc_ext_link(ld, e, ctx, "link1", true, &b->link1) ||
      !sc_ext_link(ld, e, ctx, "link2", false, &b->link2))
    return false;
  if (b->link1 == b->link2)
    return sc_ld_error(ld, e->line, "%s: link1 and link2 are the same link "
                       "'%s'", ctx, sc_ext_link_name(ld, b->link2));
  if (!sc_ld_origin(ld, sc_xml_child(e, "origin"), ctx, &b->frame1))
    return false;
  scPose w = sc_ext_world(ld, b->link1, &b->frame1);
  b->frame2 = sc_ext_in_link(ld, b->link2, &w);
  int covered[6] = {0};
  static const char *const cattrs[] = {"axis", NULL};
  for (const scXmlElem *c = sc_xml_child(e, "channel"); c;
       c = sc_xml_next(e, c, "channel")) {
    char cctx[400];
    const char *ax = sc_xml_attr(c, "axis");
    snprintf(cctx, sizeof cctx, "%s: <channel axis='%.40s'>", ctx,
             ax ? ax : "");
    unsigned mask = 0;
    if (!sc_ld_known_attrs(ld, c, cctx, cattrs, sc_ext_sid_attrs) ||
        !channel_axes(ld, c, cctx, covered, &mask))
      return false;
    scSidParams p;
    bool ok = sc_ext_sid_block(ld, c, cctx, &p);
    bool first = true;
    for (int a = 0; ok && a < 6; ++a) {
      if (!(mask & (1u << a))) continue;
      covered[a] = c->line;
      if (first)
        b->channel[a] = p;
      else
        ok = sc_ext_sid_copy(ld, &p, &b->channel[a]);
      first = false;
    }
    if (!ok) {
      if (first) sc_curve_release(&p.curve);
      return false;
    }
  }
  char missing[64] = "";
  for (int a = 0; a < 6; ++a)
    if (!covered[a]) {
      size_t used = strlen(missing);
      snprintf(missing + used, sizeof missing - used, "%s%s",
               used ? " " : "", kAxes[a]);
    }
  if (missing[0])
    return sc_ld_error(ld, e->line, "%s: axes '%s' are not covered (the "
                       "<channel> elements must cover x y z rx ry rz exactly "
                       "once)", ctx, missing);
  if (sc_ext_body(ld, b->link1) == sc_ext_body(ld, b->link2))
    return sc_ld_warn(ld, e->line, false, "%s: '%s' and '%s' are in the same "
                      "rigid body, so the bushing never deflects", ctx,
                      sc_ext_link_name(ld, b->link1),
                      sc_ext_link_name(ld, b->link2));
  return true;
}

void sc_ext_bushing_describe(const scModel *m, FILE *out) {
  static const char *const axes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < m->nbushing; ++i) {
    const scBushing *b = &m->bushing[i];
    fprintf(out, "  bushing '%s' between '%s' and '%s'\n", b->name,
            b->link1 < 0 ? "world" : m->link[b->link1].name,
            m->link[b->link2].name);
    for (int c = 0; c < 6; ++c) {
      fprintf(out, "    %-2s ", axes[c]);
      sc_ext_sid_describe_params(out, &b->channel[c], c >= 3);
    }
  }
}
