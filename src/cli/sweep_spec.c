// Reading a sweep spec and making its design (see sweep_spec.h).
#include "sweep_spec.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "sidcar/model.h"
#include "sidcar/recorder.h"
#include "sidcar/sim.h"
#include "sidcar/yaml_doc.h"

const char *const sweep_stat_names[STAT_COUNT] = {
    "static", "peak", "rms", "max", "min", "max_t", "min_t", "mean", "p2p",
    "std"};

// Summary fields a metric may name: what the physics gives (measured
// ones depend on the machine and are no metric).
static const char *const kSummaryFields[] = {
    "steps", "simulated_time_s", "rows", "settle.simulated_s",
    "settle.residual_speed", NULL};

// Options of sidcar run a spec may not give: the sweep sets them.
static const char *const kRunOwned[] = {"output", "set", "scenario", "quiet",
                                        "frames", "video", "help", NULL};

enum { kMaxPoints = 100000 };

typedef const scYamlNode Node;

typedef struct Ctx {
  const char *path;
  const scYamlDoc *doc;
  scError *err;
} Ctx;

static bool vfail(Ctx *c, int line, const char *fmt, va_list ap) {
  char what[900];
  vsnprintf(what, sizeof what, fmt, ap);
  if (line > c->doc->lines) line = c->doc->lines;
  if (line < 1) line = 1;
  sc_error_set(c->err, "%s:%d: %s", c->path, line, what);
  return false;
}

static bool fail(Ctx *c, const Node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static bool fail(Ctx *c, const Node *n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(c, n ? (int)n->line : 1, fmt, ap);
  va_end(ap);
  return false;
}

static bool fail_line(Ctx *c, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static bool fail_line(Ctx *c, int line, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(c, line, fmt, ap);
  va_end(ap);
  return false;
}

static const char *scalar(Ctx *c, const Node *n) {
  return n && n->type == SC_YAML_SCALAR ? sc_yaml_text(c->doc, n) : NULL;
}

static const char *kind(Ctx *c, const Node *n) {
  return n->type == SC_YAML_SEQUENCE  ? "a list"
         : n->type == SC_YAML_MAPPING ? "a mapping"
         : !*sc_yaml_text(c->doc, n)  ? "nothing (an empty value)"
                                      : "text";
}

static bool text(Ctx *c, const Node *n, const char *what, const char **out) {
  const char *s = scalar(c, n);
  if (!s || !*s)
    return fail(c, n, "%s must be text, not %s", what, kind(c, n));
  for (const char *p = s; *p; ++p)
    if ((unsigned char)*p < 0x20)
      return fail(c, n, "%s holds a control character", what);
  *out = s;
  return true;
}

static bool number(Ctx *c, const Node *n, const char *what, double *out) {
  const char *s = scalar(c, n);
  if (!s) return fail(c, n, "%s must be a number, not %s", what, kind(c, n));
  if (!sc_yaml_decimal(s) || sc_yaml_non_finite_word(s))
    return fail(c, n, "%s: '%.40s' is not a finite number (a decimal such "
                "as 0.5 or 1e-4)", what, s);
  double v = strtod(s, NULL);
  if (!isfinite(v)) return fail(c, n, "%s: '%.40s' is beyond 1.8e308", what, s);
  *out = v;
  return true;
}

static bool whole(Ctx *c, const Node *n, const char *what, long lo, long hi,
                  long *out) {
  double v = 0.0;
  if (!number(c, n, what, &v)) return false;
  if (v != floor(v) || v < (double)lo || v > (double)hi)
    return fail(c, n, "%s must be a whole number from %ld to %ld (got %g)",
                what, lo, hi, v);
  *out = (long)v;
  return true;
}

static char *dup_or_fail(Ctx *c, const Node *n, const char *s) {
  char *d = strdup(s);
  if (!d) fail(c, n, "out of memory");
  return d;
}

// `key` of mapping m, NULL if absent; every key must be one of `known`.
static bool keys_known(Ctx *c, const Node *m, const char *what,
                       const char *const *known) {
  for (size_t i = 0; i < m->b; ++i) {
    const Node *k = sc_yaml_kid(c->doc, m, 2 * i);
    const char *ks = scalar(c, k);
    if (!ks) return fail(c, k, "a key must be text, not %s", kind(c, k));
    bool ok = false;
    for (int j = 0; known[j]; ++j) ok |= strcmp(ks, known[j]) == 0;
    if (!ok) {
      char list[300] = "";
      for (int j = 0; known[j]; ++j) {
        size_t u = strlen(list);
        snprintf(list + u, sizeof list - u, "%s%s", j ? ", " : "", known[j]);
      }
      return fail(c, k, "%s: unknown key '%.40s' (expected %s)", what, ks,
                  list);
    }
  }
  return true;
}

static const Node *get(Ctx *c, const Node *m, const char *key) {
  for (size_t i = 0; i < m->b; ++i) {
    const char *k = scalar(c, sc_yaml_kid(c->doc, m, 2 * i));
    if (k && strcmp(k, key) == 0) return sc_yaml_kid(c->doc, m, 2 * i + 1);
  }
  return NULL;
}

// A path in the spec: relative to the spec's folder; made absolute.
static char *spec_path(Ctx *c, const Node *n, const char *what) {
  const char *s = NULL;
  if (!text(c, n, what, &s)) return NULL;
  char joined[PATH_MAX];
  if (s[0] == '/') {
    snprintf(joined, sizeof joined, "%s", s);
  } else {
    const char *slash = strrchr(c->path, '/');
    int dlen = slash ? (int)(slash - c->path) : 1;
    snprintf(joined, sizeof joined, "%.*s/%s", dlen, slash ? c->path : ".",
             s);
  }
  char real[PATH_MAX];
  if (!realpath(joined, real)) {
    fail(c, n, "%s '%.200s': no such file (paths are relative to the "
         "spec's folder)", what, s);
    return NULL;
  }
  return dup_or_fail(c, n, real);
}

static bool push(Ctx *c, const Node *n, char ***arr, int *count,
                 const char *s) {
  char **grown = realloc(*arr, (size_t)(*count + 1) * sizeof *grown);
  if (!grown) return fail(c, n, "out of memory");
  *arr = grown;
  if (!(grown[*count] = dup_or_fail(c, n, s))) return false;
  ++*count;
  return true;
}

// run: {duration: 1, shake-freq: 12, no-settle: true} -> --duration 1 ...
static bool parse_run(Ctx *c, const Node *m, SweepSpec *s) {
  if (m->type != SC_YAML_MAPPING)
    return fail(c, m, "run must be a mapping of sidcar run's options to "
                "values (duration: 1), not %s", kind(c, m));
  for (size_t i = 0; i < m->b; ++i) {
    const Node *k = sc_yaml_kid(c->doc, m, 2 * i);
    const Node *v = sc_yaml_kid(c->doc, m, 2 * i + 1);
    const char *ks, *vs;
    if (!text(c, k, "a run option", &ks)) return false;
    for (int j = 0; kRunOwned[j]; ++j)
      if (strcmp(ks, kRunOwned[j]) == 0)
        return fail(c, k, "run: '%s' is the sweep's to set (the spec's "
                    "model, scenario and parameters, --output DIR)", ks);
    int arity = sc_cmd_run_option(ks);
    if (arity < 0)
      return fail(c, k, "run: '%.40s' is not an option of sidcar run (see "
                  "sidcar run --help)", ks);
    if (!text(c, v, ks, &vs)) return false;
    char opt[200];
    snprintf(opt, sizeof opt, "--%s", ks);
    if (arity == 0) {
      if (strcmp(vs, "true") == 0) {
        if (!push(c, k, &s->run, &s->nrun, opt)) return false;
      } else if (strcmp(vs, "false") != 0) {
        return fail(c, v, "run: '%s' is a flag: true or false", ks);
      }
      continue;
    }
    if (!push(c, k, &s->run, &s->nrun, opt) ||
        !push(c, v, &s->run, &s->nrun, vs))
      return false;
  }
  return true;
}

// set: NAME or [NAME, ...]; a name with * or ? stands for every name of
// the model it matches.
static bool parse_set(Ctx *c, const Node *n, const SweepSpec *s,
                      SweepParam *p) {
  size_t count = n->type == SC_YAML_SEQUENCE ? n->b : 1;
  if (n->type == SC_YAML_MAPPING || count == 0)
    return fail(c, n, "parameter '%s': set is a --set name or a list of "
                "them", p->name);
  for (size_t i = 0; i < count; ++i) {
    const Node *e = n->type == SC_YAML_SEQUENCE ? sc_yaml_kid(c->doc, n, i)
                                                : n;
    const char *name;
    if (!text(c, e, "a --set name", &name)) return false;
    if (!strpbrk(name, "*?")) {
      if (!push(c, e, &p->set, &p->nset, name)) return false;
      continue;
    }
    char **names;
    int nn;
    if (!sc_model_settable(s->model, name, &names, &nn, c->err)) return false;
    bool ok = nn > 0 || fail(c, e, "parameter '%s': '%s' matches no "
                             "attribute of %s (`sidcar check` lists the "
                             "elements)", p->name, name, s->model);
    for (int j = 0; ok && j < nn; ++j)
      ok = push(c, e, &p->set, &p->nset, names[j]);
    sc_model_settable_free(names, nn);
    if (!ok) return false;
  }
  return true;
}

// A column's (and a plot file's) name: [A-Za-z0-9_.-]+, not "." or "..".
static bool plain_name(const char *s) {
  if (!*s || strcmp(s, ".") == 0 || strcmp(s, "..") == 0 ||
      strlen(s) > 100)
    return false;
  for (; *s; ++s)
    if (!isalnum((unsigned char)*s) && !strchr("_.-", *s)) return false;
  return true;
}

static void level_text(double v, char out[32]) { snprintf(out, 32, "%.9g", v); }

static bool parse_param(Ctx *c, const Node *k, const Node *m, SweepSpec *s,
                        SweepParam *p) {
  const char *name = NULL;
  if (!text(c, k, "a parameter name", &name)) return false;
  if (!plain_name(name))
    return fail(c, k, "parameter '%.60s': a name is letters, digits and _ . "
                "- (it heads a column)", name);
  if (!(p->name = dup_or_fail(c, k, name))) return false;
  p->line = (int)k->line;
  if (m->type != SC_YAML_MAPPING)
    return fail(c, m, "parameter '%s' must be a mapping (set, and values, "
                "range or bounds), not %s", name, kind(c, m));
  static const char *const known[] = {"set", "values", "range", "bounds",
                                      "log", NULL};
  if (!keys_known(c, m, "parameter", known)) return false;
  const Node *set = get(c, m, "set"), *values = get(c, m, "values"),
             *range = get(c, m, "range"), *bounds = get(c, m, "bounds"),
             *logn = get(c, m, "log");
  if (!set)
    return fail(c, m, "parameter '%s' needs set: the --set name(s) it "
                "sets", name);
  if (!parse_set(c, set, s, p)) return false;
  if (logn) {
    const char *ls = scalar(c, logn);
    if (!ls || (strcmp(ls, "true") != 0 && strcmp(ls, "false") != 0))
      return fail(c, logn, "parameter '%s': log is true or false", name);
    p->log = strcmp(ls, "true") == 0;
  }
  if (!!values + !!range + !!bounds != 1)
    return fail(c, m, "parameter '%s' needs one of values (a list), range "
                "{from, to, steps} or bounds [lo, hi] (Latin hypercube)",
                name);
  if (bounds) {
    if (bounds->type != SC_YAML_SEQUENCE || bounds->b != 2)
      return fail(c, bounds, "parameter '%s': bounds is [lo, hi]", name);
    if (!number(c, sc_yaml_kid(c->doc, bounds, 0), "lo", &p->lo) ||
        !number(c, sc_yaml_kid(c->doc, bounds, 1), "hi", &p->hi))
      return false;
    if (!(p->lo < p->hi))
      return fail(c, bounds, "parameter '%s': bounds need lo < hi", name);
    if (p->log && !(p->lo > 0.0))
      return fail(c, bounds, "parameter '%s': log bounds need lo > 0", name);
    p->has_bounds = p->numeric = true;
    return true;
  }
  if (range) {
    static const char *const rk[] = {"from", "to", "steps", NULL};
    if (range->type != SC_YAML_MAPPING)
      return fail(c, range, "parameter '%s': range is {from: X, to: Y, "
                  "steps: N}", name);
    if (!keys_known(c, range, "range", rk)) return false;
    const Node *from = get(c, range, "from"), *to = get(c, range, "to"),
               *steps = get(c, range, "steps");
    if (!from || !to || !steps)
      return fail(c, range, "parameter '%s': range needs from, to and "
                  "steps", name);
    double a, b;
    long n;
    if (!number(c, from, "from", &a) || !number(c, to, "to", &b) ||
        !whole(c, steps, "steps", 2, 10000, &n))
      return false;
    if (p->log && !(a > 0.0 && b > 0.0))
      return fail(c, range, "parameter '%s': a log range needs from, to > 0",
                  name);
    for (long i = 0; i < n; ++i) {
      double u = (double)i / (double)(n - 1);
      double v = p->log ? exp(log(a) + u * (log(b) - log(a)))
                        : a + u * (b - a);
      if (i == n - 1) v = b;
      char t[32];
      level_text(v, t);
      if (!push(c, range, &p->level, &p->nlevel, t)) return false;
    }
    p->numeric = true;
    p->lo = fmin(a, b);
    p->hi = fmax(a, b);
    return true;
  }
  if (values->type != SC_YAML_SEQUENCE || values->b == 0)
    return fail(c, values, "parameter '%s': values is a list of one or more "
                "values", name);
  p->numeric = true;
  for (size_t i = 0; i < values->b; ++i) {
    const Node *v = sc_yaml_kid(c->doc, values, i);
    const char *vs;
    if (!text(c, v, "a value", &vs)) return false;
    char t[32];
    if (sc_yaml_decimal(vs)) {
      double x = strtod(vs, NULL);
      if (!isfinite(x)) return fail(c, v, "'%.40s' is beyond 1.8e308", vs);
      level_text(x, t);
      vs = t;
    } else {
      p->numeric = false;
    }
    for (int j = 0; j < p->nlevel; ++j)
      if (strcmp(p->level[j], vs) == 0)
        return fail(c, v, "parameter '%s': the value %s is given twice",
                    name, vs);
    if (!push(c, v, &p->level, &p->nlevel, vs)) return false;
  }
  return true;
}

// The columns a run of the model records (for the metrics' channels).
typedef struct Columns {
  char **v;
  int n;
  bool oom;
} Columns;

static void add_column(void *user, const char *name) {
  Columns *cs = user;
  char **grown = realloc(cs->v, (size_t)(cs->n + 1) * sizeof *grown);
  if (!grown || !(grown[cs->n] = strdup(name))) {
    if (grown) cs->v = grown;
    cs->oom = true;
    return;
  }
  cs->v = grown;
  cs->n++;
}

static bool parse_metric(Ctx *c, const Node *k, const Node *m, SweepSpec *s,
                         const Columns *cols, SweepMetric *x) {
  const char *name = NULL;
  if (!text(c, k, "a metric name", &name)) return false;
  if (!plain_name(name))
    return fail(c, k, "metric '%.60s': a name is letters, digits and _ . - "
                "(it heads a column and names its plot)", name);
  for (int i = 0; i < s->nparam; ++i)
    if (strcmp(s->param[i].name, name) == 0)
      return fail(c, k, "metric '%s' has a parameter's name", name);
  if (!(x->name = dup_or_fail(c, k, name))) return false;
  x->line = (int)k->line;
  if (m->type != SC_YAML_MAPPING)
    return fail(c, m, "metric '%s' must be a mapping ({channel: NAME, stat: "
                "rms} or {summary: FIELD}), not %s", name, kind(c, m));
  static const char *const known[] = {"channel", "stat", "window", "summary",
                                      NULL};
  if (!keys_known(c, m, "metric", known)) return false;
  const Node *ch = get(c, m, "channel"), *st = get(c, m, "stat"),
             *win = get(c, m, "window"), *sum = get(c, m, "summary");
  if (!!ch == !!sum)
    return fail(c, m, "metric '%s' needs channel (with stat) or summary",
                name);
  const char *v;
  if (sum) {
    if (st || win)
      return fail(c, m, "metric '%s': a summary field takes no stat or "
                  "window", name);
    if (!text(c, sum, "summary", &v)) return false;
    bool ok = false;
    char list[200] = "";
    for (int i = 0; kSummaryFields[i]; ++i) {
      ok |= strcmp(v, kSummaryFields[i]) == 0;
      size_t u = strlen(list);
      snprintf(list + u, sizeof list - u, "%s%s", i ? ", " : "",
               kSummaryFields[i]);
    }
    if (!ok)
      return fail(c, sum, "metric '%s': summary field '%.60s' is not one of "
                  "%s (a channel's: channel and stat; measured ones depend "
                  "on the machine)", name, v, list);
    return (x->summary = dup_or_fail(c, sum, v)) != NULL;
  }
  if (!text(c, ch, "channel", &v)) return false;
  bool found = false;
  for (int i = 0; i < cols->n && !found; ++i) found = strcmp(cols->v[i], v) == 0;
  if (!found)
    return fail(c, ch, "metric '%s': '%.80s' is not a column of the run "
                "(`sidcar check %s --channels` lists them, with their units "
                "in brackets)", name, v, s->model);
  // A run with --channels records only the columns it names.
  for (int i = 0; i + 1 < s->nrun; ++i) {
    if (strcmp(s->run[i], "--channels") != 0) continue;
    const char *pat = s->run[i + 1];
    bool kept = false;
    for (const char *p = pat; p; p = strchr(p, ',') ? strchr(p, ',') + 1 : NULL)
      kept |= sc_recorder_glob(p, v);
    if (!kept)
      return fail(c, ch, "metric '%s': run's channels '%.80s' do not record "
                  "'%.80s'", name, pat, v);
  }
  if (!(x->channel = dup_or_fail(c, ch, v))) return false;
  if (!st) return fail(c, m, "metric '%s': a channel needs stat (%s, ...)",
                       name, "rms, std, peak, max, min, mean, p2p");
  const char *sv = scalar(c, st);
  x->stat = STAT_COUNT;
  for (int i = 0; sv && i < STAT_COUNT; ++i)
    if (strcmp(sv, sweep_stat_names[i]) == 0) x->stat = (SweepStat)i;
  if (x->stat == STAT_COUNT)
    return fail(c, st, "metric '%s': stat is one of static, peak, rms, "
                "std, max, min, max_t, min_t, mean, p2p", name);
  if (win) {
    if (win->type != SC_YAML_SEQUENCE || win->b != 2)
      return fail(c, win, "metric '%s': window is [t0, t1] in s", name);
    if (!number(c, sc_yaml_kid(c->doc, win, 0), "t0", &x->t0) ||
        !number(c, sc_yaml_kid(c->doc, win, 1), "t1", &x->t1))
      return false;
    if (!(x->t0 < x->t1) || x->t0 < 0.0)
      return fail(c, win, "metric '%s': window needs 0 <= t0 < t1", name);
    if (x->stat == STAT_STATIC || x->stat == STAT_MAX_T ||
        x->stat == STAT_MIN_T)
      return fail(c, st, "metric '%s': over a window, stat is rms, std, "
                  "peak, max, min, mean or p2p", name);
    x->window = true;
  }
  return true;
}

static bool parse_design(Ctx *c, const Node *n, SweepSpec *s) {
  const char *v = scalar(c, n);
  if (v && strcmp(v, "factorial") == 0) return true;
  if (!v && n->type == SC_YAML_MAPPING) {
    static const char *const known[] = {"type", "points", "seed", NULL};
    if (!keys_known(c, n, "design", known)) return false;
    const Node *t = get(c, n, "type"), *pts = get(c, n, "points"),
               *seed = get(c, n, "seed");
    const char *tv = t ? scalar(c, t) : NULL;
    if (tv && strcmp(tv, "factorial") == 0 && !pts && !seed) return true;
    if (!tv || strcmp(tv, "lhs") != 0)
      return fail(c, t ? t : n, "design type is factorial or lhs");
    long np, sd;
    if (!pts || !seed)
      return fail(c, n, "a Latin hypercube needs points and seed");
    if (!whole(c, pts, "points", 1, kMaxPoints, &np) ||
        !whole(c, seed, "seed", 0, 2147483647L, &sd))
      return false;
    s->lhs = true;
    s->lhs_points = (int)np;
    s->seed = (unsigned long long)sd;
    return true;
  }
  return fail(c, n, "design is factorial or {type: lhs, points: N, seed: "
              "S}");
}

static bool parse_slurm(Ctx *c, const Node *n, SweepSpec *s) {
  static const char *const known[] = {"chunk", "sbatch", NULL};
  if (n->type != SC_YAML_MAPPING)
    return fail(c, n, "slurm is a mapping (chunk, sbatch)");
  if (!keys_known(c, n, "slurm", known)) return false;
  const Node *ch = get(c, n, "chunk"), *sb = get(c, n, "sbatch");
  long chunk;
  if (ch && !whole(c, ch, "chunk", 1, kMaxPoints, &chunk)) return false;
  if (ch) s->chunk = (int)chunk;
  if (sb) {
    if (sb->type != SC_YAML_SEQUENCE)
      return fail(c, sb, "slurm sbatch is a list of sbatch options "
                  "(['--partition=debug', '--time=00:10:00'])");
    for (size_t i = 0; i < sb->b; ++i) {
      const Node *e = sc_yaml_kid(c->doc, sb, i);
      const char *v;
      if (!text(c, e, "an sbatch option", &v)) return false;
      if (v[0] != '-')
        return fail(c, e, "sbatch option '%.40s' does not start with '-'", v);
      if (!push(c, e, &s->sbatch, &s->nsbatch, v)) return false;
    }
  }
  return true;
}

// splitmix64: the same stream on every machine for one seed.
static unsigned long long next_random(unsigned long long *state) {
  unsigned long long z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

static double uniform(unsigned long long *state) {
  return (double)(next_random(state) >> 11) * 0x1.0p-53; // [0, 1)
}

static bool make_design(Ctx *c, const Node *root, SweepSpec *s) {
  long long n = 1;
  if (s->lhs) {
    n = s->lhs_points;
  } else {
    for (int j = 0; j < s->nparam; ++j) {
      n *= s->param[j].nlevel;
      if (n > kMaxPoints)
        return fail(c, root, "the full factorial has more than %d points",
                    kMaxPoints);
    }
  }
  s->npoint = (int)n;
  s->value = calloc((size_t)n, sizeof *s->value);
  if (!s->value) return fail(c, root, "out of memory");
  for (int i = 0; i < s->npoint; ++i)
    if (!(s->value[i] = calloc((size_t)s->nparam + 1, sizeof(char *))))
      return fail(c, root, "out of memory");
  if (!s->lhs) {
    // The first parameter varies slowest (the spec's order, row-major).
    for (int i = 0; i < s->npoint; ++i) {
      long long rest = i;
      for (int j = s->nparam - 1; j >= 0; --j) {
        const SweepParam *p = &s->param[j];
        if (!(s->value[i][j] = strdup(p->level[rest % p->nlevel])))
          return fail(c, root, "out of memory");
        rest /= p->nlevel;
      }
    }
    return true;
  }
  // Latin hypercube: each parameter's range in n equal strata, one point
  // in each, the strata shuffled per parameter (Fisher-Yates).
  unsigned long long state = s->seed;
  int *perm = malloc((size_t)n * sizeof *perm);
  if (!perm) return fail(c, root, "out of memory");
  for (int j = 0; j < s->nparam; ++j) {
    const SweepParam *p = &s->param[j];
    for (int i = 0; i < n; ++i) perm[i] = i;
    for (int i = (int)n - 1; i > 0; --i) {
      int r = (int)(next_random(&state) % (unsigned long long)(i + 1));
      int t = perm[i];
      perm[i] = perm[r];
      perm[r] = t;
    }
    for (int i = 0; i < n; ++i) {
      double u = ((double)perm[i] + uniform(&state)) / (double)n;
      double v = p->log ? exp(log(p->lo) + u * (log(p->hi) - log(p->lo)))
                        : p->lo + u * (p->hi - p->lo);
      char t[32];
      level_text(v, t);
      if (!(s->value[i][j] = strdup(t))) {
        free(perm);
        return fail(c, root, "out of memory");
      }
    }
  }
  free(perm);
  return true;
}

// Every point loads with its --set: a bad name or value is the spec's
// error, before anything runs.
static bool check_points(Ctx *c, SweepSpec *s) {
  int nov = 0;
  for (int j = 0; j < s->nparam; ++j) nov += s->param[j].nset;
  scOverride *ov = calloc((size_t)nov + 1, sizeof *ov);
  int *owner = calloc((size_t)nov + 1, sizeof *owner);
  if (!ov || !owner) {
    free(ov);
    free(owner);
    return fail(c, NULL, "out of memory");
  }
  bool ok = true;
  for (int i = 0; ok && i < s->npoint; ++i) {
    int k = 0;
    for (int j = 0; j < s->nparam; ++j)
      for (int q = 0; q < s->param[j].nset; ++q, ++k) {
        ov[k].name = s->param[j].set[q];
        ov[k].value = s->value[i][j];
        owner[k] = j;
      }
    scLoadOptions lo = {NULL};
    scError e = {{0}};
    scModel *m = sc_model_load_urdf_set(s->model, &lo, ov, nov, &e);
    if (m) {
      sc_model_free(m);
      continue;
    }
    // The parameter whose --set the message names, else the first.
    int who = 0;
    for (int q = 0; q < nov; ++q) {
      char head[400];
      snprintf(head, sizeof head, "option --set %s=", ov[q].name);
      if (strncmp(e.message, head, strlen(head)) == 0) who = owner[q];
    }
    sc_error_set(c->err, "%s:%d: parameter '%s', point %d: %s", c->path,
                 s->param[who].line, s->param[who].name, i, e.message);
    ok = false;
  }
  free(ov);
  free(owner);
  return ok;
}

static bool parse_root(Ctx *c, SweepSpec *s) {
  const Node *root = sc_yaml_root(c->doc);
  if (!root || root->type != SC_YAML_MAPPING)
    return fail(c, root, "a sweep spec is a mapping (model, scenario, run, "
                "parameters, design, metrics, slurm)");
  static const char *const known[] = {"model",  "scenario", "run",
                                      "parameters", "design", "metrics",
                                      "slurm", NULL};
  if (!keys_known(c, root, "sweep spec", known)) return false;
  const Node *n;
  if (!(n = get(c, root, "model")))
    return fail(c, root, "a sweep spec needs model: FILE.urdf");
  if (!(s->model = spec_path(c, n, "model"))) return false;
  if ((n = get(c, root, "scenario")) &&
      !(s->scenario = spec_path(c, n, "scenario")))
    return false;
  if ((n = get(c, root, "run")) && !parse_run(c, n, s)) return false;
  if ((n = get(c, root, "slurm")) && !parse_slurm(c, n, s)) return false;
  const Node *params = get(c, root, "parameters");
  if (!params || params->type != SC_YAML_MAPPING || params->b == 0)
    return fail(c, params ? params : root, "a sweep spec needs parameters: "
                "a mapping of names to {set, values | range | bounds}");
  s->param = calloc(params->b, sizeof *s->param);
  if (!s->param) return fail(c, params, "out of memory");
  for (size_t i = 0; i < params->b; ++i) {
    const Node *k = sc_yaml_kid(c->doc, params, 2 * i);
    if (!parse_param(c, k, sc_yaml_kid(c->doc, params, 2 * i + 1), s,
                     &s->param[s->nparam++]))
      return false;
  }
  if ((n = get(c, root, "design")) && !parse_design(c, n, s)) return false;
  for (int j = 0; j < s->nparam; ++j) {
    const SweepParam *p = &s->param[j];
    if (s->lhs && !p->has_bounds && p->nlevel > 0 && !p->numeric)
      return fail_line(c, p->line, "parameter '%s': a Latin hypercube "
                       "needs numbers", p->name);
    if (!s->lhs && p->has_bounds)
      return fail_line(c, p->line, "parameter '%s': bounds are for design "
                       "lhs; a factorial takes values or a range", p->name);
    if (s->lhs && !p->has_bounds) {
      // a range or numeric values: their extremes are the bounds
      SweepParam *q = &s->param[j];
      q->lo = INFINITY, q->hi = -INFINITY;
      for (int l = 0; l < q->nlevel; ++l) {
        double v = strtod(q->level[l], NULL);
        q->lo = fmin(q->lo, v), q->hi = fmax(q->hi, v);
      }
      if (!(q->lo < q->hi))
        return fail_line(c, p->line, "parameter '%s': a Latin hypercube "
                         "needs lo < hi", p->name);
    }
  }
  Columns cols = {NULL, 0, false};
  const Node *metrics = get(c, root, "metrics");
  bool ok = true;
  if (!metrics || metrics->type != SC_YAML_MAPPING || metrics->b == 0) {
    ok = fail(c, metrics ? metrics : root, "a sweep spec needs metrics: a "
              "mapping of names to {channel, stat, window} or {summary}");
  } else {
    // The run's columns: from the model as written (the parameters change
    // values, not which columns a run records).
    scLoadOptions lo = {NULL};
    scModel *m = sc_model_load_urdf(s->model, &lo, c->err);
    scSimOptions so = sc_sim_default_options();
    scSim *sim = m && !sc_model_blocks_run(m, c->err)
                     ? sc_sim_create(m, &so, c->err) : NULL;
    ok = sim && sc_recorder_columns(sim, add_column, &cols, c->err) >= 0 &&
         !cols.oom;
    if (!ok && cols.oom) sc_error_set(c->err, "out of memory");
    sc_sim_destroy(sim);
    sc_model_free(m);
    s->metric = ok ? calloc(metrics->b, sizeof *s->metric) : NULL;
    if (ok && !s->metric) ok = fail(c, metrics, "out of memory");
    for (size_t i = 0; ok && i < metrics->b; ++i) {
      const Node *k = sc_yaml_kid(c->doc, metrics, 2 * i);
      ok = parse_metric(c, k, sc_yaml_kid(c->doc, metrics, 2 * i + 1), s,
                        &cols, &s->metric[s->nmetric++]);
    }
  }
  for (int i = 0; i < cols.n; ++i) free(cols.v[i]);
  free(cols.v);
  return ok && make_design(c, root, s) && check_points(c, s);
}

bool sweep_spec_load(const char *path, SweepSpec *s, scError *err) {
  memset(s, 0, sizeof *s);
  s->chunk = 1;
  scYamlDoc doc;
  bool ok = sc_yaml_doc_load(path, "a sweep spec", &doc, err);
  if (ok && !(s->path = strdup(path))) {
    sc_error_set(err, "out of memory");
    ok = false;
  }
  if (ok) {
    Ctx c = {path, &doc, err};
    ok = parse_root(&c, s);
  }
  sc_yaml_doc_free(&doc);
  if (!ok) sweep_spec_free(s);
  return ok;
}

static void free_strings(char **v, int n) {
  for (int i = 0; v && i < n; ++i) free(v[i]);
  free(v);
}

void sweep_spec_free(SweepSpec *s) {
  free(s->path);
  free(s->model);
  free(s->scenario);
  free_strings(s->run, s->nrun);
  for (int j = 0; j < s->nparam; ++j) {
    free(s->param[j].name);
    free_strings(s->param[j].set, s->param[j].nset);
    free_strings(s->param[j].level, s->param[j].nlevel);
  }
  free(s->param);
  for (int i = 0; i < s->nmetric; ++i) {
    free(s->metric[i].name);
    free(s->metric[i].summary);
    free(s->metric[i].channel);
  }
  free(s->metric);
  free_strings(s->sbatch, s->nsbatch);
  for (int i = 0; s->value && i < s->npoint; ++i)
    free_strings(s->value[i], s->nparam);
  free(s->value);
  memset(s, 0, sizeof *s);
}
