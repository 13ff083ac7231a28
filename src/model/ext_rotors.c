// sidcar:rotors: the rotors that spin about axes fixed in one housing
// (scRotors in model.h). model="reduced" marks their bodies (scBody
// .rotor): a run solves their spins itself (src/sim/rotors.c).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

// The body a joint's child link belongs to.
static int child_body(const scModel *m, int j) {
  return m->link[m->joint[j].child].body;
}

static int parent_body(const scModel *m, int j) {
  return m->link[m->joint[j].parent].body;
}

// `joints`: hinges, each on the housing or on another's child; stored
// parents first.
static bool read_joints(scLoader *ld, const scXmlElem *e, const char *ctx,
                        scRotors *r) {
  scModel *m = ld->m;
  const char *v = sc_xml_attr(e, "joints");
  if (!v)
    return sc_ld_error(ld, e->line, "%s: missing attribute 'joints' (the "
                       "hinges of the rotors)", ctx);
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", v);
  int list[SC_ROTORS_MAX], n = 0;
  for (char *tok = strtok(buf, " \t\r\n"); tok; tok = strtok(NULL, " \t\r\n")) {
    if (n == SC_ROTORS_MAX)
      return sc_ld_error(ld, e->line, "%s: 'joints': more than %d", ctx,
                         SC_ROTORS_MAX);
    int j = sc_names_find(&ld->joint_ix, tok);
    if (j < 0)
      return sc_ld_error(ld, e->line, "%s: 'joints': unknown joint '%.80s'",
                         ctx, tok);
    const scJoint *J = &m->joint[j];
    if (J->type != SC_JOINT_CONTINUOUS &&
        !(J->type == SC_JOINT_REVOLUTE && !J->has_limits))
      return sc_ld_error(ld, e->line, "%s: 'joints': joint '%.80s' is %s; "
                         "a rotor turns on a continuous (or unlimited "
                         "revolute) joint", ctx, tok,
                         J->has_limits ? "a limited revolute"
                                       : sc_joint_type_names[J->type]);
    for (int k = 0; k < n; ++k)
      if (list[k] == j)
        return sc_ld_error(ld, e->line, "%s: 'joints': joint '%.80s' is "
                           "listed twice", ctx, tok);
    list[n++] = j;
  }
  if (n == 0) return sc_ld_error(ld, e->line, "%s: 'joints' is empty", ctx);
  // parents first: a joint goes once its parent is the housing or placed
  r->njoint = 0;
  bool placed[SC_ROTORS_MAX] = {false};
  for (bool grew = true; grew;) {
    grew = false;
    for (int k = 0; k < n; ++k) {
      if (placed[k]) continue;
      int pb = parent_body(m, list[k]);
      bool ok = pb == r->housing;
      for (int i = 0; i < r->njoint && !ok; ++i)
        ok = child_body(m, r->joint[i]) == pb;
      if (!ok) continue;
      r->joint[r->njoint++] = list[k];
      placed[k] = grew = true;
    }
  }
  for (int k = 0; k < n; ++k)
    if (!placed[k])
      return sc_ld_error(ld, e->line, "%s: 'joints': joint '%.80s' turns "
                         "link '%s' on link '%s', which is neither the "
                         "housing '%s' nor turned by another listed joint",
                         ctx, m->joint[list[k]].name,
                         m->link[m->joint[list[k]].child].name,
                         m->link[m->joint[list[k]].parent].name,
                         m->link[m->body[r->housing].root_link].name);
  return true;
}

// Nothing but listed joints (and a reduced engine's parts) hangs on a
// rotor, and no loop joint holds one: its motion is its spin alone.
static bool check_closed(scLoader *ld, const scXmlElem *e, const char *ctx,
                         const scRotors *r) {
  scModel *m = ld->m;
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *J = &m->joint[j];
    int pb = parent_body(m, j), cb = child_body(m, j);
    if (J->type == SC_JOINT_FIXED || pb == cb) continue;
    bool on_rotor = false, listed = false;
    for (int i = 0; i < r->njoint; ++i) {
      on_rotor = on_rotor || child_body(m, r->joint[i]) == pb;
      listed = listed || r->joint[i] == j;
    }
    if (on_rotor && !listed && !m->body[cb].reduced)
      return sc_ld_error(ld, e->line, "%s: model=\"reduced\": joint '%s' "
                         "hangs on the rotor '%s' but is not in 'joints' "
                         "(a multibody sidcar:engine's crank pins cannot: "
                         "give the engine model=\"reduced\" before this "
                         "element)", ctx, J->name, m->link[J->parent].name);
  }
  for (int i = 0; i < m->nloop; ++i) {
    const scLoopJoint *lp = &m->loop[i];
    for (int k = 0; k < r->njoint; ++k) {
      int b = child_body(m, r->joint[k]);
      if ((lp->link1 >= 0 && m->link[lp->link1].body == b) ||
          (lp->link2 >= 0 && m->link[lp->link2].body == b))
        return sc_ld_error(ld, e->line, "%s: model=\"reduced\": loop '%s' "
                           "holds the rotor '%s'; a reduced rotor only "
                           "spins on its hinge", ctx, lp->name,
                           m->link[m->body[b].root_link].name);
    }
  }
  return true;
}

bool sc_ext_rotors(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "housing", "joints", "model",
                                      NULL};
  char ctx[300] = "sidcar:rotors";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:rotors '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, "rotors", &name)) return false;
  for (int i = 0; i < m->nrotors; ++i) {
    if (strcmp(m->rotors[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:rotors of that name "
                         "already exists (line %d)", ctx, m->rotors[i].line);
    }
  }
  scRotors *r = sc_ld_push(ld, &m->rotors, &m->nrotors, sizeof *r);
  if (!r) {
    free(name);
    return false;
  }
  r->name = name;
  r->line = e->line;
  int hl = -1;
  if (!sc_ext_link(ld, e, ctx, "housing", false, &hl)) return false;
  r->housing = sc_ext_body(ld, hl);
  if (m->body[r->housing].is_world)
    return sc_ld_error(ld, e->line, "%s: the housing '%s' is fixed to the "
                       "world; it must be a moving body", ctx,
                       m->link[hl].name);
  if (!read_joints(ld, e, ctx, r)) return false;
  const char *v = sc_xml_attr(e, "model");
  if (!v || strcmp(v, "multibody") == 0) return true;
  if (strcmp(v, "reduced") != 0)
    return sc_ld_error(ld, e->line, "%s: 'model' is '%.40s'; it must be "
                       "'multibody' (the hinges in ODE) or 'reduced' (the "
                       "spins as the rotors' own coordinates)", ctx, v);
  for (int k = 0; k < r->njoint; ++k) {
    int b = child_body(m, r->joint[k]);
    if (m->body[b].rotor)
      return sc_ld_error(ld, e->line, "%s: link '%s' is a rotor of another "
                         "sidcar:rotors", ctx,
                         m->link[m->body[b].root_link].name);
  }
  if (!check_closed(ld, e, ctx, r)) return false;
  r->reduced = true;
  for (int k = 0; k < r->njoint; ++k)
    m->body[child_body(m, r->joint[k])].rotor = true;
  return true;
}

void sc_ext_rotors_describe(const scModel *m, FILE *out) {
  if (m->nrotors > 0) fprintf(out, "rotors          %d\n", m->nrotors);
  for (int i = 0; i < m->nrotors; ++i)
    fprintf(out, "  rotors '%s' in '%s': %d hinges, model %s\n",
            m->rotors[i].name,
            m->link[m->body[m->rotors[i].housing].root_link].name,
            m->rotors[i].njoint,
            m->rotors[i].reduced ? "reduced (spins: the rotors' own solve)"
                                 : "multibody");
}
