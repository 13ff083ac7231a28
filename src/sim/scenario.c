// Scenario files: YAML time tables of commands, parsed with libyaml.
#include "sidcar/scenario.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef struct Ctx {
  const char *path;
  yaml_document_t *doc;
  scError *err;
} Ctx;

static int line_of(const yaml_node_t *n) { return (int)n->start_mark.line + 1; }

static bool fail(Ctx *c, const yaml_node_t *n, const char *what) {
  sc_error_set(c->err, "%s:%d: %s", c->path, n ? line_of(n) : 0, what);
  return false;
}

static const char *scalar(const yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value
                                          : NULL;
}

static bool number(Ctx *c, const yaml_node_t *n, const char *what,
                   double *out) {
  const char *s = scalar(n);
  char msg[256];
  if (!s) {
    snprintf(msg, sizeof msg, "%s must be a number", what);
    return fail(c, n, msg);
  }
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != 0 || !isfinite(v)) {
    snprintf(msg, sizeof msg, "%s: '%.40s' is not a finite number", what, s);
    return fail(c, n, msg);
  }
  *out = v;
  return true;
}

static bool parse_points(Ctx *c, const yaml_node_t *seq, scScenarioInput *in) {
  if (seq->type != YAML_SEQUENCE_NODE)
    return fail(c, seq, "points must be a list of [t, value] pairs");
  yaml_node_item_t *it = seq->data.sequence.items.start;
  size_t n = (size_t)(seq->data.sequence.items.top - it);
  if (n == 0) return fail(c, seq, "an input needs at least one point");
  in->t = malloc(n * sizeof *in->t);
  in->v = malloc(n * sizeof *in->v);
  if (!in->t || !in->v) return fail(c, seq, "out of memory");
  for (size_t i = 0; i < n; ++i) {
    yaml_node_t *pt = yaml_document_get_node(c->doc, it[i]);
    if (!pt || pt->type != YAML_SEQUENCE_NODE ||
        pt->data.sequence.items.top - pt->data.sequence.items.start != 2)
      return fail(c, pt ? pt : seq, "a point must be [t, value]");
    yaml_node_t *tn = yaml_document_get_node(c->doc, pt->data.sequence.items.start[0]);
    yaml_node_t *vn = yaml_document_get_node(c->doc, pt->data.sequence.items.start[1]);
    if (!number(c, tn, "t", &in->t[i]) || !number(c, vn, "value", &in->v[i]))
      return false;
    if (i > 0 && !(in->t[i] > in->t[i - 1])) {
      char msg[200];
      snprintf(msg, sizeof msg, "input '%s': t = %g is not after %g (points "
               "must be in increasing time order)", in->name, in->t[i],
               in->t[i - 1]);
      return fail(c, tn, msg);
    }
    in->n = i + 1;
  }
  return true;
}

static bool parse_input(Ctx *c, const char *name, const yaml_node_t *key,
                        const yaml_node_t *val, scScenarioInput *in) {
  in->name = strdup(name);
  in->line = line_of(key);
  in->interp = SC_INTERP_LINEAR;
  if (!in->name) return fail(c, key, "out of memory");
  if (val->type == YAML_SEQUENCE_NODE) return parse_points(c, val, in);
  if (val->type != YAML_MAPPING_NODE)
    return fail(c, val, "an input is a list of [t, value] points or a "
                        "mapping {interp, points}");
  const yaml_node_t *points = NULL;
  for (yaml_node_pair_t *p = val->data.mapping.pairs.start;
       p < val->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(c->doc, p->value);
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
      snprintf(msg, sizeof msg, "input '%s': unknown key '%.40s' (expected "
               "interp, points)", name, ks ? ks : "?");
      return fail(c, k, msg);
    }
  }
  if (!points) return fail(c, val, "input needs points: [[t, value], ...]");
  return parse_points(c, points, in);
}

static bool parse_root(Ctx *c, scScenario *s) {
  yaml_node_t *root = yaml_document_get_root_node(c->doc);
  if (!root) {
    sc_error_set(c->err, "%s: empty scenario", c->path);
    return false;
  }
  if (root->type != YAML_MAPPING_NODE)
    return fail(c, root, "a scenario is a mapping (duration, dt, inputs)");
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start;
       p < root->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(c->doc, p->value);
    const char *ks = scalar(k);
    if (ks && strcmp(ks, "duration") == 0) {
      if (!number(c, v, "duration", &s->duration)) return false;
      if (!(s->duration > 0.0)) return fail(c, v, "duration must be > 0");
    } else if (ks && strcmp(ks, "dt") == 0) {
      if (!number(c, v, "dt", &s->dt)) return false;
      if (!(s->dt > 0.0)) return fail(c, v, "dt must be > 0");
    } else if (ks && strcmp(ks, "slope") == 0) {
      // Road grade [%]: a scenario of a hill start carries its hill.
      if (!number(c, v, "slope", &s->slope_pct)) return false;
      if (!(fabs(s->slope_pct) <= 100.0))
        return fail(c, v, "slope must be within -100..100 % (45 degrees)");
      s->has_slope = true;
    } else if (ks && strcmp(ks, "inputs") == 0) {
      if (v->type != YAML_MAPPING_NODE)
        return fail(c, v, "inputs must be a mapping of input names");
      size_t n = (size_t)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
      s->input = calloc(n + 1, sizeof *s->input);
      if (!s->input) return fail(c, v, "out of memory");
      for (yaml_node_pair_t *q = v->data.mapping.pairs.start;
           q < v->data.mapping.pairs.top; ++q) {
        yaml_node_t *ik = yaml_document_get_node(c->doc, q->key);
        yaml_node_t *iv = yaml_document_get_node(c->doc, q->value);
        const char *name = scalar(ik);
        if (!name || !*name) return fail(c, ik, "an input name must be text");
        if (sc_scenario_find(s, name)) {
          char msg[200];
          snprintf(msg, sizeof msg, "input '%.60s' is given twice", name);
          return fail(c, ik, msg);
        }
        if (!parse_input(c, name, ik, iv, &s->input[s->ninput++]))
          return false;
      }
    } else {
      char msg[200];
      snprintf(msg, sizeof msg, "unknown key '%.40s' (expected duration, dt, "
               "slope, inputs)", ks ? ks : "?");
      return fail(c, k, msg);
    }
  }
  return true;
}

scScenario *sc_scenario_load(const char *path, scError *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    sc_error_set(err, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  scScenario *s = calloc(1, sizeof *s);
  yaml_parser_t parser;
  yaml_document_t doc;
  bool parsed = false, ok = false;
  if (s && (s->path = strdup(path)) && yaml_parser_initialize(&parser)) {
    yaml_parser_set_input_file(&parser, fp);
    parsed = yaml_parser_load(&parser, &doc);
    if (!parsed) {
      sc_error_set(err, "%s:%zu: YAML: %s", path,
                   parser.problem_mark.line + 1,
                   parser.problem ? parser.problem : "syntax error");
    } else {
      Ctx c = {path, &doc, err};
      ok = parse_root(&c, s);
      yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
  } else {
    sc_error_set(err, "%s: out of memory", path);
  }
  fclose(fp);
  if (!ok) {
    sc_scenario_free(s);
    return NULL;
  }
  return s;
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
