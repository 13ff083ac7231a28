// Scenario files: YAML time tables of commands, parsed with libyaml.
#include "sidcar/scenario.h"
#include "sidcar/yaml_doc.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

// The document: the YAML reader's compact tree (sidcar/yaml_doc.h).
typedef scYamlNode Node;
typedef scYamlDoc Doc;
enum { SCALAR = SC_YAML_SCALAR, SEQUENCE = SC_YAML_SEQUENCE,
       MAPPING = SC_YAML_MAPPING };
typedef const Node CNode; // what the parser below reads

typedef struct Ctx {
  const char *path;
  const Doc *doc;
  scError *err;
  int lines; // the file's: an empty node at its end is put on the last
} Ctx;

static int line_of(const CNode *n) { return (int)n->line; }

static bool fail(Ctx *c, const CNode *n, const char *what) {
  int line = n ? line_of(n) : 1;
  sc_error_set(c->err, "%s:%d: %s", c->path, line > c->lines ? c->lines : line,
               what);
  return false;
}

static const char *text_of(const Doc *d, const Node *n) {
  return sc_yaml_text(d, n);
}

static const char *scalar_in(const Doc *d, const CNode *n) {
  return n && n->type == SCALAR ? text_of(d, n) : NULL;
}
#define scalar(n) scalar_in(c->doc, (n))

// Child i of a collection (a mapping's key k is 2k, its value 2k + 1).
static const Node *kid(const Doc *d, const Node *n, size_t i) {
  return sc_yaml_kid(d, n, i);
}


static bool has_control(const char *text) {
  for (const unsigned char *p = (const unsigned char *)text; *p; ++p)
    if (*p < 0x20 || *p == 0x7f) return true;
  return false;
}

static const char *node_kind_in(const Doc *d, const CNode *n) {
  return !n ? "nothing"
         : n->type == SEQUENCE   ? "a list"
         : n->type == MAPPING    ? "a mapping"
         : !*text_of(d, n)       ? "nothing (an empty value)"
                                 : "text";
}
#define node_kind(n) node_kind_in(c->doc, (n))

#define decimal sc_yaml_decimal
#define non_finite_word sc_yaml_non_finite_word

static bool number(Ctx *c, const CNode *n, const char *what,
                   double *out) {
  const char *s = scalar(n);
  char msg[256];
  if (!s) {
    snprintf(msg, sizeof msg, "%s must be a number, not %s", what,
             node_kind(n));
    return fail(c, n, msg);
  }
  if (!*s) {
    snprintf(msg, sizeof msg, "%s has no value (a number goes here)", what);
    return fail(c, n, msg);
  }
  if (non_finite_word(s)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a finite number", what,
             sc_yaml_shown(s).s);
    return fail(c, n, msg);
  }
  if (!decimal(s)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a number (a decimal such "
             "as 0.5 or 1e-4)", what, sc_yaml_shown(s).s);
    return fail(c, n, msg);
  }
  double v = strtod(s, NULL);
  if (!isfinite(v)) {
    snprintf(msg, sizeof msg, "%s: '%s' is not a finite number (beyond "
             "1.8e308)", what, sc_yaml_shown(s).s);
    return fail(c, n, msg);
  }
  *out = v;
  return true;
}

static bool parse_points(Ctx *c, const CNode *seq, scScenarioInput *in) {
  if (seq->type != SEQUENCE)
    return fail(c, seq, "points must be a list of [t, value] pairs");
  size_t n = seq->b;
  if (n == 0) return fail(c, seq, "an input needs at least one point");
  in->t = malloc(n * sizeof *in->t);
  in->v = malloc(n * sizeof *in->v);
  if (!in->t || !in->v) return fail(c, seq, "out of memory");
  for (size_t i = 0; i < n; ++i) {
    CNode *pt = kid(c->doc, seq, i);
    if (pt->type != SEQUENCE || pt->b != 2)
      return fail(c, pt, "a point must be [t, value] (two numbers in "
                         "brackets)");
    CNode *tn = kid(c->doc, pt, 0), *vn = kid(c->doc, pt, 1);
    if (!number(c, tn, "t", &in->t[i]) || !number(c, vn, "value", &in->v[i]))
      return false;
    if (i > 0 && !(in->t[i] > in->t[i - 1])) {
      char msg[200];
      snprintf(msg, sizeof msg, "input '%s': t = %g is not after %g (points "
               "must be in increasing time order)", sc_yaml_shown(in->name).s,
               in->t[i], in->t[i - 1]);
      return fail(c, tn, msg);
    }
    in->n = i + 1;
  }
  return true;
}

static bool parse_input(Ctx *c, const char *name, const CNode *key,
                        const CNode *val, scScenarioInput *in) {
  in->name = strdup(name);
  in->line = line_of(key);
  in->interp = SC_INTERP_LINEAR;
  if (!in->name) return fail(c, key, "out of memory");
  if (val->type == SEQUENCE) return parse_points(c, val, in);
  if (val->type != MAPPING) {
    char msg[200];
    snprintf(msg, sizeof msg, "input '%s': an input is a list of [t, value] "
             "points or a mapping {interp, points}, not %s", sc_yaml_shown(name).s,
             node_kind(val));
    return fail(c, val, msg);
  }
  const CNode *points = NULL;
  for (size_t p = 0; p < val->b; ++p) {
    CNode *k = kid(c->doc, val, 2 * p), *v = kid(c->doc, val, 2 * p + 1);
    const char *ks = scalar(k);
    if (ks && strcmp(ks, "points") == 0) {
      points = v;
    } else if (ks && strcmp(ks, "interp") == 0) {
      const char *vs = scalar(v);
      if (vs && strcmp(vs, "linear") == 0) in->interp = SC_INTERP_LINEAR;
      else if (vs && strcmp(vs, "step") == 0) in->interp = SC_INTERP_STEP;
      else return fail(c, v, "interp must be linear or step");
    } else {
      char msg[200];
      if (!ks) return fail(c, k, "a key must be text, not a list or mapping");
      snprintf(msg, sizeof msg, "input '%s': unknown key '%s' (expected "
               "interp, points)", sc_yaml_shown(name).s, sc_yaml_shown(ks).s);
      return fail(c, k, msg);
    }
  }
  if (!points) return fail(c, val, "input needs points: [[t, value], ...]");
  return parse_points(c, points, in);
}

static bool parse_root(Ctx *c, scScenario *s) {
  CNode *root =
      c->doc->root == UINT32_MAX ? NULL : &c->doc->node[c->doc->root];
  if (!root || (root->type == SCALAR && !*scalar(root) && root->plain)) {
    sc_error_set(c->err, "%s:1: empty scenario: no duration, dt, slope or "
                 "inputs (an empty file, or nothing but comments)", c->path);
    return false;
  }
  if (root->type != MAPPING)
    return fail(c, root, "a scenario is a mapping (duration, dt, erp, "
                         "slope, initial_speed, inputs)");
  for (size_t p = 0; p < root->b; ++p) {
    CNode *k = kid(c->doc, root, 2 * p);
    CNode *v = kid(c->doc, root, 2 * p + 1);
    const char *ks = scalar(k);
    if (!ks) return fail(c, k, "a key must be text, not a list or mapping");
    if (strcmp(ks, "duration") == 0) {
      if (!number(c, v, "duration", &s->duration)) return false;
      if (!(s->duration > 0.0)) return fail(c, v, "duration must be > 0");
      s->duration_line = line_of(v);
    } else if (strcmp(ks, "dt") == 0) {
      if (!number(c, v, "dt", &s->dt)) return false;
      if (!(s->dt > 0.0)) return fail(c, v, "dt must be > 0");
      s->dt_line = line_of(v);
    } else if (strcmp(ks, "erp") == 0) {
      // ODE's error reduction for the model's joints (a model with joints
      // on fast-turning bodies needs more than ODE's 0.2).
      if (!number(c, v, "erp", &s->erp)) return false;
      if (!(s->erp > 0.0 && s->erp <= 1.0))
        return fail(c, v, "erp must be in (0, 1]");
    } else if (strcmp(ks, "slope") == 0) {
      // Road grade [%]: a scenario of a hill start carries its hill.
      if (!number(c, v, "slope", &s->slope_pct)) return false;
      if (!(fabs(s->slope_pct) <= 100.0))
        return fail(c, v, "slope must be within -100..100 % (45 degrees)");
      s->has_slope = true;
    } else if (strcmp(ks, "initial_speed") == 0) {
      // A coast-down or a brake stop starts rolling, not from a drive-up.
      if (!number(c, v, "initial_speed", &s->initial_speed)) return false;
      if (!(fabs(s->initial_speed) <= SC_MAX_INITIAL_SPEED))
        return fail(c, v, "initial_speed must be within -100..100 m/s");
      s->has_initial_speed = true;
      s->initial_speed_line = line_of(v);
    } else if (strcmp(ks, "inputs") == 0) {
      if (v->type != MAPPING) {
        char msg[200];
        snprintf(msg, sizeof msg, "inputs must be a mapping of input names "
                 "to tables, not %s", node_kind(v));
        return fail(c, v, msg);
      }
      size_t n = v->b;
      s->input = calloc(n + 1, sizeof *s->input);
      if (!s->input) return fail(c, v, "out of memory");
      for (size_t q = 0; q < n; ++q) {
        CNode *ik = kid(c->doc, v, 2 * q);
        CNode *iv = kid(c->doc, v, 2 * q + 1);
        const char *name = scalar(ik);
        if (!name || !*name) return fail(c, ik, "an input name must be text");
        if (has_control(name)) {
          char msg[200];
          snprintf(msg, sizeof msg, "input name '%s' has a control "
                   "character", sc_yaml_shown(name).s);
          return fail(c, ik, msg);
        }
        if (sc_scenario_find(s, name)) {
          char msg[200];
          snprintf(msg, sizeof msg, "input '%s' is given twice",
                   sc_yaml_shown(name).s);
          return fail(c, ik, msg);
        }
        if (!parse_input(c, name, ik, iv, &s->input[s->ninput++]))
          return false;
      }
    } else {
      char msg[200];
      snprintf(msg, sizeof msg, "unknown key '%s' (expected duration, dt, "
               "erp, slope, initial_speed, inputs)", sc_yaml_shown(ks).s);
      return fail(c, k, msg);
    }
  }
  return true;
}

// The scenario of a document read (ok) or not; frees the document.
static scScenario *finish_load(Doc *doc, bool ok, const char *path,
                               scError *err) {
  scScenario *s = NULL;
  if (ok && (!(s = calloc(1, sizeof *s)) || !(s->path = strdup(path)))) {
    sc_error_set(err, "%s: out of memory", path);
    ok = false;
  }
  if (ok) {
    Ctx c = {path, doc, err, doc->lines};
    ok = parse_root(&c, s);
  }
  sc_yaml_doc_free(doc);
  if (!ok) {
    sc_scenario_free(s);
    return NULL;
  }
  return s;
}

scScenario *sc_scenario_load(const char *path, scError *err) {
  Doc doc;
  bool ok = sc_yaml_doc_load(path, "a scenario", &doc, err);
  return finish_load(&doc, ok, path, err);
}

scScenario *sc_scenario_load_string(const char *text, size_t size,
                                    const char *path, scError *err) {
  Doc doc;
  bool ok = sc_yaml_doc_read(text, size, path, "a scenario", &doc, err);
  return finish_load(&doc, ok, path, err);
}

void sc_scenario_free(scScenario *s) {
  if (!s) return;
  for (size_t i = 0; i < s->ninput; ++i) {
    free(s->input[i].name);
    free(s->input[i].t);
    free(s->input[i].v);
  }
  free(s->input);
  free(s->path);
  free(s);
}

const scScenarioInput *sc_scenario_find(const scScenario *s,
                                        const char *name) {
  for (size_t i = 0; i < s->ninput; ++i)
    if (s->input[i].name && strcmp(s->input[i].name, name) == 0)
      return &s->input[i];
  return NULL;
}

double sc_scenario_value(const scScenarioInput *in, double t, double *rate) {
  scTimeTable tab = {in->interp, in->n, in->t, in->v};
  return sc_time_table_value(&tab, t, rate);
}
