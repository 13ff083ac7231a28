// The link tree from the XML, checked before urdfdom builds it (urdfdom
// loops for ever on a link with two parents): unique names, known links,
// one parent per link, no cycles, exactly one root. Puts links in tree
// order: the root first, every link after its parent, children in the
// order of their joints in the file; joint i-1 holds link i.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "loader.h"

typedef struct Tree {
  int nl, nj;
  const scXmlElem **L, **J;   // document order
  const char **lname, **jname;
  int *jparent, *jchild;      // per joint: link (document index)
  int *parent_of;             // per link: joint (document index), -1
  int *state, *order, *stack, *kid_first, *kid;
} Tree;

static void tree_free(Tree *t) {
  free(t->L);
  free(t->J);
  free(t->lname);
  free(t->jname);
  free(t->jparent);
  free(t->jchild);
  free(t->parent_of);
  free(t->state);
  free(t->order);
  free(t->stack);
  free(t->kid_first);
  free(t->kid);
}

static bool fail(Tree *t, bool ok) {
  tree_free(t);
  return ok;
}

static int child_line(const scXmlElem *j, const char *tag) {
  const scXmlElem *c = sc_xml_child(j, tag);
  return c ? c->line : j->line;
}

bool sc_urdf_tree(scLoader *ld) {
  Tree t;
  memset(&t, 0, sizeof t);
  const scXmlElem *robot = ld->robot;
  t.nl = sc_xml_count(robot, "link");
  t.nj = sc_xml_count(robot, "joint");
  size_t nl = (size_t)t.nl, nj = (size_t)t.nj + 1;
  t.L = malloc(nl * sizeof *t.L);
  t.J = malloc(nj * sizeof *t.J);
  t.lname = malloc(nl * sizeof *t.lname);
  t.jname = malloc(nj * sizeof *t.jname);
  t.jparent = malloc(nj * sizeof(int));
  t.jchild = malloc(nj * sizeof(int));
  t.parent_of = malloc(nl * sizeof(int));
  t.state = calloc(nl, sizeof(int));
  t.order = malloc(nl * sizeof(int));
  t.stack = malloc(nl * sizeof(int));
  t.kid_first = calloc(nl + 1, sizeof(int));
  t.kid = malloc(nj * sizeof(int));
  if (!t.L || !t.J || !t.lname || !t.jname || !t.jparent || !t.jchild ||
      !t.parent_of || !t.state || !t.order || !t.stack || !t.kid_first ||
      !t.kid)
    return fail(&t, sc_ld_oom(ld));
  int il = 0, ij = 0;
  for (int i = 0; i < robot->nchild; ++i) {
    const scXmlElem *c = robot->child[i];
    if (strcmp(c->name, "link") == 0) {
      t.L[il] = c;
      t.lname[il++] = sc_xml_attr(c, "name");
    } else if (strcmp(c->name, "joint") == 0) {
      t.J[ij] = c;
      t.jname[ij++] = sc_xml_attr(c, "name");
    }
  }
  // unique names
  scNameIndex lix, jix;
  int d1, d2;
  if (!sc_names_build(&lix, t.lname, t.nl, &d1, &d2))
    return fail(&t, sc_ld_oom(ld));
  if (d2 >= 0) {
    sc_names_free(&lix);
    return fail(&t, sc_ld_error(ld, t.L[d2]->line, "link '%.80s' is defined "
                                "twice (first at line %d)", t.lname[d2],
                                t.L[d1]->line));
  }
  if (!sc_names_build(&jix, t.jname, t.nj, &d1, &d2)) {
    sc_names_free(&lix);
    return fail(&t, sc_ld_oom(ld));
  }
  sc_names_free(&jix);
  if (d2 >= 0) {
    sc_names_free(&lix);
    return fail(&t, sc_ld_error(ld, t.J[d2]->line, "joint '%.80s' is "
                                "defined twice (first at line %d)",
                                t.jname[d2], t.J[d1]->line));
  }
  // references and one parent per link
  for (int l = 0; l < t.nl; ++l) t.parent_of[l] = -1;
  bool ok = true;
  for (int j = 0; j < t.nj && ok; ++j) {
    const scXmlElem *J = t.J[j];
    const char *pn = sc_xml_attr(sc_xml_child(J, "parent"), "link");
    const char *cn = sc_xml_attr(sc_xml_child(J, "child"), "link");
    int p = sc_names_find(&lix, pn), c = sc_names_find(&lix, cn);
    if (p < 0)
      ok = sc_ld_error(ld, child_line(J, "parent"), "joint '%.80s': unknown "
                       "parent link '%.80s'", t.jname[j], pn);
    else if (c < 0)
      ok = sc_ld_error(ld, child_line(J, "child"), "joint '%.80s': unknown "
                       "child link '%.80s'", t.jname[j], cn);
    else if (p == c)
      ok = sc_ld_error(ld, J->line, "joint '%.80s': the parent and the child "
                       "are the same link '%.80s'", t.jname[j], pn);
    else if (t.parent_of[c] >= 0)
      ok = sc_ld_error(ld, child_line(J, "child"), "joint '%.80s': link "
                       "'%.80s' already has a parent joint ('%.80s', line "
                       "%d); a URDF link has one parent (close a loop with "
                       "sidcar:loop)", t.jname[j], cn,
                       t.jname[t.parent_of[c]], t.J[t.parent_of[c]]->line);
    if (ok) {
      t.jparent[j] = p;
      t.jchild[j] = c;
      t.parent_of[c] = j;
    }
  }
  sc_names_free(&lix);
  if (!ok) return fail(&t, false);
  // no cycles: walk up from every link (state 1 on the path, 2 done)
  for (int l = 0; l < t.nl; ++l) {
    int n = 0, x = l;
    while (x >= 0 && t.state[x] == 0) {
      t.state[x] = 1;
      t.stack[n++] = x;
      x = t.parent_of[x] >= 0 ? t.jparent[t.parent_of[x]] : -1;
    }
    if (x >= 0 && t.state[x] == 1) {
      int j = t.parent_of[x];
      return fail(&t, sc_ld_error(ld, t.J[j]->line, "joint '%.80s' closes a "
                                  "cycle: link '%.80s' is its own ancestor "
                                  "(a URDF is a tree; close a loop with "
                                  "sidcar:loop)", t.jname[j], t.lname[x]));
    }
    for (int i = 0; i < n; ++i) t.state[t.stack[i]] = 2;
  }
  // exactly one root
  int root = -1;
  for (int l = 0; l < t.nl; ++l) {
    if (t.parent_of[l] >= 0) continue;
    if (root >= 0)
      return fail(&t, sc_ld_error(ld, t.L[l]->line, "links '%.80s' (line %d)"
                                  " and '%.80s' both have no parent joint: a "
                                  "URDF has exactly one root link",
                                  t.lname[root], t.L[root]->line,
                                  t.lname[l]));
    root = l;
  }
  // children of each link, in joint order (counting sort)
  for (int j = 0; j < t.nj; ++j) t.kid_first[t.jparent[j] + 1]++;
  for (int l = 0; l < t.nl; ++l) t.kid_first[l + 1] += t.kid_first[l];
  for (int l = 0; l < t.nl; ++l) t.state[l] = t.kid_first[l];
  for (int j = 0; j < t.nj; ++j) t.kid[t.state[t.jparent[j]]++] = j;
  // pre-order walk from the root (explicit stack; children pushed reversed)
  int n = 0, sp = 0;
  t.stack[sp++] = root;
  while (sp > 0) {
    int l = t.stack[--sp];
    t.order[n++] = l;
    for (int k = t.kid_first[l + 1] - 1; k >= t.kid_first[l]; --k)
      t.stack[sp++] = t.jchild[t.kid[k]];
  }
  // the model's links and joints, in that order
  scModel *m = ld->m;
  m->link = calloc(nl, sizeof *m->link);
  m->joint = calloc(nj, sizeof *m->joint);
  ld->link_xml = malloc(nl * sizeof *ld->link_xml);
  ld->joint_xml = malloc(nj * sizeof *ld->joint_xml);
  int *model_of = t.state; // document link -> model link
  int *first[2], *count[2];
  for (int k = 0; k < 2; ++k) {
    first[k] = malloc(nl * sizeof(int));
    count[k] = malloc(nl * sizeof(int));
  }
  if (!m->link || !m->joint || !ld->link_xml || !ld->joint_xml ||
      !first[0] || !first[1] || !count[0] || !count[1]) {
    for (int k = 0; k < 2; ++k) {
      free(first[k]);
      free(count[k]);
    }
    return fail(&t, sc_ld_oom(ld));
  }
  m->nlink = t.nl;
  m->njoint = t.nj;
  for (int i = 0; i < t.nl; ++i) model_of[t.order[i]] = i;
  for (int i = 0; i < t.nl; ++i) {
    int d = t.order[i];
    scLink *L = &m->link[i];
    ld->link_xml[i] = t.L[d];
    L->name = sc_ld_strdup(ld, t.lname[d]);
    if (!L->name) ok = false;
    L->line = t.L[d]->line;
    L->parent_joint = i > 0 ? i - 1 : -1;
    L->body = -1;
    for (int k = 0; k < 2; ++k) {
      first[k][i] = ld->kept_first[k][d];
      count[k][i] = ld->kept_count[k][d];
    }
    if (i == 0) continue;
    int j = t.parent_of[d];
    scJoint *J = &m->joint[i - 1];
    ld->joint_xml[i - 1] = t.J[j];
    J->name = sc_ld_strdup(ld, t.jname[j]);
    if (!J->name) ok = false;
    J->line = t.J[j]->line;
    J->parent = model_of[t.jparent[j]];
    J->child = i;
    J->sid = -1;
  }
  for (int k = 0; k < 2; ++k) {
    free(ld->kept_first[k]);
    free(ld->kept_count[k]);
    ld->kept_first[k] = first[k];
    ld->kept_count[k] = count[k];
  }
  tree_free(&t);
  if (!ok) return false;
  // "world" names the fixed ground; only the root may have that name
  for (int i = 1; i < m->nlink; ++i)
    if (strcmp(m->link[i].name, "world") == 0)
      return sc_ld_error(ld, m->link[i].line, "link 'world' has a parent "
                         "joint: the name 'world' means the fixed ground and "
                         "only the root link may have it");
  const char **names = malloc(nl * sizeof *names);
  if (!names) return sc_ld_oom(ld);
  for (int i = 0; i < m->nlink; ++i) names[i] = m->link[i].name;
  ok = sc_names_build(&ld->link_ix, names, m->nlink, NULL, NULL);
  for (int i = 0; i < m->njoint; ++i) names[i] = m->joint[i].name;
  ok = ok && sc_names_build(&ld->joint_ix, names, m->njoint, NULL, NULL);
  free(names);
  return ok || sc_ld_oom(ld);
}
