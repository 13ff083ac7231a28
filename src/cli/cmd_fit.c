// sidcar fit: SID parameters from measured data (docs/fit.md) — sine
// tests (|K*| and loss angle against frequency, amplitude, preload) or
// force-displacement histories, fitted by least squares through the rig's
// own simulation (include/sidcar/fit.h).
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "commands.h"
#include "gnuplot.h"
#include "options.h"
#include "sidcar/fit.h"
#include "sidcar/output_file.h"
#include "sidcar/table_file.h"

enum { kMaxHistories = 16 };

typedef struct FitArgs {
  const char *sine, *history, *fix, *start, *bound, *table_x, *json, *plot;
  const char *joint;
  double from, table_nodes, samples, max_evals;
  int backbone, scheme, stiffness, omega2;
} FitArgs;

static const char *const kSchemes[] = {"exact", "paper", "reversal", NULL};
static const scSidScheme kSchemeValue[] = {SC_SID_EXACT, SC_SID_PAPER,
                                           SC_SID_REVERSAL};
static const char *const kStiffness[] = {"secant", "tangent", NULL};
static const char *const kOmega2[] = {"tied", "free", NULL};

#define NUM(name, field, unit, def, help) \
  SC_OPT_NUM(name, &a->field, unit, def, help)

static void make_spec(FitArgs *a, scOption *opt, scCommandSpec *spec) {
  scOption table[] = {
      SC_OPT_STR("sine", &a->sine, "none",
                 "sine tests: columns f [Hz], X [m], preload [m], |K*| "
                 "[N/m], loss angle [deg]"),
      SC_OPT_STR_AS("history", "FILE[,FILE]", &a->history, "none",
                    "force-displacement histories: columns t [s], x [m], f "
                    "[N], driven through the rig from rest"),
      NUM("from", from, "s", "0",
          "histories: residuals from this time on (the rig runs from the "
          "first sample)"),
      {"backbone", SC_OPT_CHOICE, &a->backbone, "", "linear",
       "the backbone: linear, stop (+ compression stop), stops (+ both), "
       "table", sc_fit_backbone_names, false, NULL},
      NUM("table-nodes", table_nodes, "-", "9",
          "backbone table: nodes, evenly over the data's deflections"),
      SC_OPT_STR_AS("table-x", "X,X,...", &a->table_x, "even",
                    "backbone table: the nodes' abscissae [m], increasing"),
      {"scheme", SC_OPT_CHOICE, &a->scheme, "", "exact",
       "the SID law to fit (docs/sid.md)", kSchemes, false, NULL},
      {"stiffness", SC_OPT_CHOICE, &a->stiffness, "", "secant",
       "stiffness that drives the damping", kStiffness, false, NULL},
      {"omega2", SC_OPT_CHOICE, &a->omega2, "", "tied",
       "tied: omega2 = omega1 (eq. 26), one rate fitted; free: both (the "
       "data rarely tell them apart)", kOmega2, false, NULL},
      SC_OPT_STR_AS("fix", "NAME=V,...", &a->fix, "none",
                    "hold parameters at these values"),
      SC_OPT_STR_AS("start", "NAME=V,...", &a->start, "from the data",
                    "start values"),
      SC_OPT_STR_AS("bound", "NAME=LO:HI,...", &a->bound, "none",
                    "keep parameters within bounds"),
      NUM("samples-per-cycle", samples, "-", "512",
          "sine tests: the simulation's samples a cycle, 16..65536"),
      NUM("max-evals", max_evals, "-", "200 (free parameters + 2) a start",
          "residual evaluations at most a start (the Jacobian's "
          "differences count); exit 1 when they run out"),
      SC_OPT_STR_AS("joint", "JOINT", &a->joint, "JOINT",
                    "the joint named in the printed sidcar:sid element"),
      SC_OPT_STR("json", &a->json, "none",
                 "the result as JSON: parameters, intervals, residuals"),
      SC_OPT_STR("plot", &a->plot, "none",
                 "PNG: measured against fitted |K*| and loss angle, loops"),
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  memcpy(opt, table, sizeof table);
  static const char *no_positional[1];
  spec->name = "fit";
  spec->usage = "sidcar fit (--sine FILE | --history FILE[,FILE]) "
                "[--backbone linear|stop|stops|table] [options]";
  spec->summary =
      "Fits one SID element (backbone, tg(phi), omega1, omega2) to measured\n"
      "sine tests or force-displacement histories by least squares through\n"
      "the rig's own simulation, and prints the parameters with their 95 %\n"
      "intervals, the residual of every datum and the sidcar:sid element.\n"
      "Parameter names for --fix, --start, --bound: k, loss, omega1, omega2,\n"
      "stop-gap, stop-coef, stop-exp, rebound-gap, rebound-coef, rebound-exp,\n"
      "f1..fN (the table's forces). Exit 1 when the fit does not converge.";
  spec->options = opt;
  spec->positional = no_positional;
  spec->max_positional = 0;
}

// A whole finite number, or false with why it is not.
static bool parse_finite(const char *text, double *v,
                                 const char **why) {
  char *end;
  *v = strtod(text, &end);
  *why = "is not a number";
  if (end == text || *end != 0) return false;
  *why = "is not finite";
  return isfinite(*v);
}

// One "NAME=VALUE" (or "NAME=LO:HI") item of a list option into params.
static bool apply_item(const char *option, const char *item, scFitParam *p,
                       int n, scError *err) {
  const char *eq = strchr(item, '=');
  if (!eq || eq == item) {
    sc_error_set(err, "option --%s: '%s' is not NAME=%s", option, item,
                 strcmp(option, "bound") == 0 ? "LO:HI" : "VALUE");
    return false;
  }
  char name[32];
  size_t len = (size_t)(eq - item);
  if (len >= sizeof name) len = sizeof name - 1;
  memcpy(name, item, len);
  name[len] = 0;
  int i = sc_fit_param_index(p, n, name);
  if (i < 0 && strcmp(name, "omega2") == 0) {
    sc_error_set(err, "option --%s: omega2 is tied to omega1 (eq. 26); "
                      "give --omega2 free to fit, fix or bound it", option);
    return false;
  }
  if (i < 0) {
    char names[512] = "";
    for (int j = 0; j < n; ++j) {
      if (j > 8 && p[j].name[0] == 'f') {
        strcat(names, ", ... f");
        snprintf(names + strlen(names), 16, "%d", n - j + 9 - 1);
        break;
      }
      if (j) strcat(names, ", ");
      strcat(names, p[j].name);
    }
    sc_error_set(err, "option --%s: no parameter '%s' with this backbone "
                      "(%s)", option, name, names);
    return false;
  }
  const char *why;
  if (strcmp(option, "bound") == 0) {
    const char *colon = strchr(eq + 1, ':');
    char lo_text[64];
    size_t ll = colon ? (size_t)(colon - eq - 1) : 0;
    if (!colon || ll >= sizeof lo_text) {
      sc_error_set(err, "option --bound: '%s' is not NAME=LO:HI", item);
      return false;
    }
    memcpy(lo_text, eq + 1, ll);
    lo_text[ll] = 0;
    double lo, hi;
    if (!parse_finite(lo_text, &lo, &why) ||
        !parse_finite(colon + 1, &hi, &why) || !(lo < hi)) {
      sc_error_set(err, "option --bound: '%s' needs two numbers LO < HI",
                   item);
      return false;
    }
    p[i].lo = lo;
    p[i].hi = hi;
    return true;
  }
  double v;
  if (!parse_finite(eq + 1, &v, &why)) {
    sc_error_set(err, "option --%s: '%s': the value %s", option, item, why);
    return false;
  }
  p[i].value = v;
  if (strcmp(option, "fix") == 0) p[i].fixed = true;
  return true;
}

// A comma-separated list option applied item by item.
static bool apply_list(const char *option, const char *text, scFitParam *p,
                       int n, scError *err) {
  if (!text) return true;
  char *copy = strdup(text);
  if (!copy) {
    sc_error_set(err, "out of memory");
    return false;
  }
  bool ok = true;
  char *save = NULL;
  for (char *item = strtok_r(copy, ",", &save); ok && item;
       item = strtok_r(NULL, ",", &save))
    ok = apply_item(option, item, p, n, err);
  free(copy);
  return ok;
}

static bool read_sine(const char *path, scFitPoint **out, size_t *n,
                      scError *err) {
  static const char *const names[] = {"f", "X", "preload", "|K*|", "loss"};
  scTable tab;
  if (!sc_table_read(path, 5, names, false, 1, &tab, err)) return false;
  *out = calloc(tab.rows, sizeof **out);
  if (!*out) {
    sc_table_free(&tab);
    sc_error_set(err, "%s: out of memory", path);
    return false;
  }
  for (size_t r = 0; r < tab.rows; ++r) {
    const double *v = &tab.value[r * 5];
    scFitPoint *q = &(*out)[r];
    *q = (scFitPoint){v[0], v[1], v[2], v[3], v[4], tab.line[r]};
    const char *why = !(q->freq_hz > 0)     ? "the frequency f must be > 0"
                      : !(q->amplitude > 0) ? "the amplitude X must be > 0"
                      : !(q->stiffness > 0) ? "|K*| must be > 0"
                      : !(q->loss_deg > 0 && q->loss_deg < 90)
                          ? "the loss angle must be in (0, 90) degrees"
                          : NULL;
    if (why) {
      sc_error_set(err, "%s:%zu: %s", path, tab.line[r], why);
      sc_table_free(&tab);
      return false;
    }
  }
  *n = tab.rows;
  sc_table_free(&tab);
  return true;
}

typedef struct Histories {
  size_t n;
  scFitHistory h[kMaxHistories];
  char *names[kMaxHistories];
  double *t[kMaxHistories], *x[kMaxHistories], *f[kMaxHistories];
} Histories;

static void histories_free(Histories *H) {
  for (size_t i = 0; i < H->n; ++i) {
    free(H->names[i]);
    free(H->t[i]);
    free(H->x[i]);
    free(H->f[i]);
  }
}

static bool read_histories(const char *list, double from, Histories *H,
                           scError *err) {
  char *copy = strdup(list);
  if (!copy) {
    sc_error_set(err, "out of memory");
    return false;
  }
  bool ok = true;
  char *save = NULL;
  for (char *path = strtok_r(copy, ",", &save); ok && path;
       path = strtok_r(NULL, ",", &save)) {
    if (H->n == kMaxHistories) {
      sc_error_set(err, "option --history: at most %d files", kMaxHistories);
      ok = false;
      break;
    }
    static const char *const names[] = {"t", "x", "f"};
    scTable tab;
    if (!sc_table_read(path, 3, names, true, 3, &tab, err)) {
      ok = false;
      break;
    }
    size_t i = H->n++;
    H->names[i] = strdup(path);
    H->t[i] = malloc(tab.rows * sizeof(double));
    H->x[i] = malloc(tab.rows * sizeof(double));
    H->f[i] = malloc(tab.rows * sizeof(double));
    ok = H->names[i] && H->t[i] && H->x[i] && H->f[i];
    if (ok) {
      sc_table_column(&tab, 0, H->t[i]);
      sc_table_column(&tab, 1, H->x[i]);
      sc_table_column(&tab, 2, H->f[i]);
      if (!(H->t[i][tab.rows - 2] >= from)) {
        sc_error_set(err, "option --from: %g s is after %s's last row that "
                          "has a force (t = %g s)", from, path,
                     H->t[i][tab.rows - 2]);
        ok = false;
      }
    } else {
      sc_error_set(err, "%s: out of memory", path);
    }
    H->h[i] = (scFitHistory){H->names[i], tab.rows, H->t[i], H->x[i], H->f[i],
                             from};
    sc_table_free(&tab);
  }
  free(copy);
  return ok;
}

// "X,X,..." into the problem's table nodes.
static bool parse_table_x(const char *text, scFitProblem *pb, scError *err) {
  const char *p = text;
  pb->ntable = 0;
  while (*p) {
    char item[64];
    size_t len = strcspn(p, ",");
    if (len >= sizeof item || pb->ntable == SC_FIT_TABLE_MAX) {
      sc_error_set(err, "option --table-x: at most %d numbers",
                   SC_FIT_TABLE_MAX);
      return false;
    }
    memcpy(item, p, len);
    item[len] = 0;
    double v;
    const char *why;
    if (!parse_finite(item, &v, &why)) {
      sc_error_set(err, "option --table-x: '%s' %s", item, why);
      return false;
    }
    if (pb->ntable > 0 && !(v > pb->table_x[pb->ntable - 1])) {
      sc_error_set(err, "option --table-x: the abscissae must increase (%g "
                        "after %g)", v, pb->table_x[pb->ntable - 1]);
      return false;
    }
    pb->table_x[pb->ntable++] = v;
    p += len;
    if (*p == ',') ++p;
  }
  if (pb->ntable < 2) {
    sc_error_set(err, "option --table-x: needs at least 2 numbers");
    return false;
  }
  return true;
}

static const char *identifiability_text(int level) {
  return level == 0 ? "identified" : level == 1 ? "weak" : "none";
}

static void print_result(FILE *out, const scFitProblem *pb,
                         const scFitResult *r, const char *joint) {
  fprintf(out, "%s in %d evaluations; RMS residual %.3g %%\n\n",
          r->converged ? "converged" : "NOT converged", r->evaluations,
          100.0 * r->rms);
  fprintf(out, "%-13s %-13s %-29s %-6s %s\n", "parameter", "value",
          "95 % interval", "unit", "");
  for (int i = 0; i < r->nparam; ++i) {
    const scFitParam *q = &r->param[i];
    char ci[64];
    if (q->fixed)
      snprintf(ci, sizeof ci, "(fixed)");
    else if (q->identifiability == 2)
      snprintf(ci, sizeof ci, "(no effect on the data)");
    else
      snprintf(ci, sizeof ci, "%.4g .. %.4g", q->ci_lo, q->ci_hi);
    const char *note = q->fixed ? "" : q->identifiability == 1
                                           ? "weakly identifiable"
                                       : q->identifiability == 2
                                           ? "not identifiable"
                                           : "";
    fprintf(out, "%-13s %-13.6g %-29s %-6s %s\n", q->name, q->value, ci,
            q->unit, note);
  }
  if (pb->npoints) {
    fprintf(out, "\nsine tests  %-8s %-10s %-10s %-11s %-11s %-7s %-9s "
                 "%-9s %s\n",
            "f[Hz]", "X[m]", "preload[m]", "|K*|[N/m]", "fit", "dK[%]",
            "loss[deg]", "fit", "dtg[%]");
    for (size_t i = 0; i < pb->npoints; ++i) {
      const scFitPoint *q = &pb->points[i];
      fprintf(out, "line %-6zu %-8.4g %-10.4g %-10.4g %-11.5g %-11.5g "
                   "%-7.3f %-9.4f %-9.4f %.3f\n",
              q->line, q->freq_hz, q->amplitude, q->preload, q->stiffness,
              r->point_stiffness[i], 100.0 * expm1(r->point_res_k[i]),
              q->loss_deg, r->point_loss_deg[i],
              100.0 * expm1(r->point_res_tg[i]));
    }
  }
  if (pb->nhistories) {
    fprintf(out, "\nhistories (RMS of f_fit - f over RMS of f, t >= %g s)\n",
            pb->histories[0].t_from);
    for (size_t h = 0; h < pb->nhistories; ++h)
      fprintf(out, "  %-40s %.3g %%\n", pb->histories[h].name,
              100.0 * r->history_rms[h]);
  }
  const scSidParams *e = &r->params;
  fprintf(out, "\nthe element:\n<sidcar:sid joint=\"%s\"", joint);
  if (e->curve.kind == SC_CURVE_LINEAR) fprintf(out, " k=\"%.6g\"", e->curve.k);
  fprintf(out, " loss=\"%.6g\" omega1=\"%.6g\" omega2=\"%.6g\"", e->loss,
          e->omega1, e->omega2);
  if (e->scheme != SC_SID_EXACT)
    fprintf(out, " scheme=\"%s\"", sc_sid_scheme_name(e->scheme));
  if (e->stiffness != SC_SID_SECANT)
    fprintf(out, " stiffness=\"%s\"", sc_sid_stiffness_name(e->stiffness));
  const scStop *stops[2] = {&e->curve.compression, &e->curve.rebound};
  bool children = e->curve.kind == SC_CURVE_TABLE ||
                  (e->curve.kind == SC_CURVE_LINEAR &&
                   (stops[0]->enabled || stops[1]->enabled));
  if (!children) {
    fputs("/>\n", out);
    return;
  }
  fputs(">\n", out);
  if (e->curve.kind == SC_CURVE_TABLE) {
    fputs("  <table>", out);
    for (size_t i = 0; i < e->curve.count; ++i)
      fprintf(out, "%s%.6g %.6g", i ? "  " : "", e->curve.x[i], e->curve.f[i]);
    fputs("</table>\n", out);
  }
  for (int s = 0; s < 2 && e->curve.kind == SC_CURVE_LINEAR; ++s) {
    if (!stops[s]->enabled) continue;
    fprintf(out, "  <stop side=\"%s\" gap=\"%.6g\" coef=\"%.6g\" "
                 "exp=\"%.6g\"/>\n",
            s == 0 ? "compression" : "rebound", stops[s]->gap, stops[s]->coef,
            stops[s]->exponent);
  }
  fputs("</sidcar:sid>\n", out);
}

static void json_number(FILE *out, double v) {
  if (isfinite(v))
    fprintf(out, "%.9g", v);
  else
    fputs("null", out);
}

static void json_string(FILE *out, const char *s) {
  fputc('"', out);
  for (; *s; ++s) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(out, "\\%c", c);
    else if (c < 0x20)
      fprintf(out, "\\u%04x", c);
    else
      fputc(c, out);
  }
  fputc('"', out);
}

static void write_json(FILE *out, const scFitProblem *pb,
                       const scFitResult *r) {
  fprintf(out, "{\n  \"backbone\": \"%s\",\n  \"scheme\": \"%s\",\n",
          sc_fit_backbone_names[pb->backbone], sc_sid_scheme_name(pb->scheme));
  fprintf(out, "  \"converged\": %s,\n  \"evaluations\": %d,\n  \"rms\": ",
          r->converged ? "true" : "false", r->evaluations);
  json_number(out, r->rms);
  fprintf(out, ",\n  \"misfit\": %s,\n  \"loss_slope\": ",
          r->misfit ? "true" : "false");
  json_number(out, r->loss_slope);
  fputs(",\n  \"parameters\": [", out);
  for (int i = 0; i < r->nparam; ++i) {
    const scFitParam *q = &r->param[i];
    fprintf(out, "%s\n    {\"name\": \"%s\", \"unit\": \"%s\", \"value\": ",
            i ? "," : "", q->name, q->unit);
    json_number(out, q->value);
    fputs(", \"ci95\": [", out);
    json_number(out, q->ci_lo);
    fputs(", ", out);
    json_number(out, q->ci_hi);
    fprintf(out, "], \"fixed\": %s, \"identifiability\": \"%s\"}",
            q->fixed ? "true" : "false",
            identifiability_text(q->identifiability));
  }
  fputs("\n  ],\n  \"sine_tests\": [", out);
  for (size_t i = 0; i < pb->npoints; ++i) {
    const scFitPoint *q = &pb->points[i];
    fprintf(out, "%s\n    {\"line\": %zu, \"freq_hz\": ", i ? "," : "",
            q->line);
    double v[] = {q->freq_hz, q->amplitude, q->preload, q->stiffness,
                  r->point_stiffness[i], q->loss_deg, r->point_loss_deg[i]};
    static const char *const key[] = {NULL, "amplitude", "preload",
                                      "stiffness", "stiffness_fit",
                                      "loss_deg", "loss_deg_fit"};
    for (int k = 0; k < 7; ++k) {
      if (k) fprintf(out, ", \"%s\": ", key[k]);
      json_number(out, v[k]);
    }
    fputc('}', out);
  }
  fputs("\n  ],\n  \"histories\": [", out);
  for (size_t h = 0; h < pb->nhistories; ++h) {
    fprintf(out, "%s\n    {\"file\": ", h ? "," : "");
    json_string(out, pb->histories[h].name);
    fputs(", \"rms\": ", out);
    json_number(out, r->history_rms[h]);
    fputc('}', out);
  }
  fputs("\n  ]\n}\n", out);
}

// Sine tests grouped by (preload, amplitude), each group by frequency, a
// gnuplot data block per group.
static int compare_points(const void *a, const void *b) {
  const scFitPoint *p = *(const scFitPoint *const *)a;
  const scFitPoint *q = *(const scFitPoint *const *)b;
  if (p->preload != q->preload) return p->preload < q->preload ? -1 : 1;
  if (p->amplitude != q->amplitude) return p->amplitude < q->amplitude ? -1 : 1;
  return (p->freq_hz > q->freq_hz) - (p->freq_hz < q->freq_hz);
}

static bool plot(const scFitProblem *pb, const scFitResult *r,
                 const char *png, scError *err) {
  char data[] = "/tmp/sidcar-fit-XXXXXX";
  int fd = mkstemp(data);
  FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (!fp) {
    sc_error_set(err, "--plot: cannot create a temporary data file");
    return false;
  }
  int groups = 0;
  char(*label)[64] = calloc(pb->npoints + 1, sizeof *label);
  if (!label) {
    fclose(fp);
    unlink(data);
    sc_error_set(err, "--plot: out of memory");
    return false;
  }
  if (pb->npoints) {
    const scFitPoint **order = malloc(pb->npoints * sizeof *order);
    if (!order) {
      fclose(fp);
      unlink(data);
      free(label);
      sc_error_set(err, "--plot: out of memory");
      return false;
    }
    for (size_t i = 0; i < pb->npoints; ++i) order[i] = &pb->points[i];
    qsort(order, pb->npoints, sizeof *order, compare_points);
    for (size_t k = 0; k < pb->npoints; ++k) {
      const scFitPoint *q = order[k];
      size_t i = (size_t)(q - pb->points);
      if (k == 0 || q->preload != order[k - 1]->preload ||
          q->amplitude != order[k - 1]->amplitude) {
        if (k) fputs("\n\n", fp);
        snprintf(label[groups], sizeof label[groups],
                 "X %.3g mm, preload %.3g mm", 1e3 * q->amplitude,
                 1e3 * q->preload);
        ++groups;
      }
      fprintf(fp, "%.9g %.9g %.9g %.9g %.9g\n", q->freq_hz, q->stiffness,
              r->point_stiffness[i], q->loss_deg, r->point_loss_deg[i]);
    }
    free(order);
    fputs("\n\n", fp);
  }
  // The histories: x, measured f, fitted f, one block each.
  for (size_t h = 0; h < pb->nhistories; ++h) {
    const scFitHistory *d = &pb->histories[h];
    for (size_t i = 0; i + 1 < d->n; ++i)
      if (d->t[i] >= d->t_from)
        fprintf(fp, "%.9g %.9g %.9g\n", d->x[i], d->f[i], r->history_f[h][i]);
    fputs("\n\n", fp);
  }
  bool ok = fclose(fp) == 0;
  char *script = NULL;
  size_t len = 0;
  FILE *s = ok ? open_memstream(&script, &len) : NULL;
  if (!s) {
    unlink(data);
    free(label);
    sc_error_set(err, "--plot: cannot write the temporary data file");
    return false;
  }
  int panels = (pb->npoints ? 2 : 0) + (pb->nhistories ? 1 : 0);
  fprintf(s, "set terminal pngcairo size %d,600 font 'sans,11'\nset output ",
          600 * panels + 200);
  sc_gnuplot_quote(s, png);
  fprintf(s, "\nset grid\nset key inside right center vertical font "
             "',9'\nset offsets graph 0.03, graph 0.03, graph 0.05, graph "
             "0.05\nset multiplot layout 1,%d title 'sidcar fit: measured "
             "(points; grey in the loops) and fitted (lines), RMS residual "
             "%.3g %%'\n", panels, 100.0 * r->rms);
  // One clause per group and column: points measured, lines fitted.
  static const struct { const char *title, *ylabel; int meas, fit; }
      kPanel[2] = {{"dynamic stiffness", "|K*| [N/m]", 2, 3},
                   {"loss angle", "loss angle [deg]", 4, 5}};
  for (int k = 0; pb->npoints && k < 2; ++k) {
    fprintf(s, "set logscale x\nset xlabel 'f [Hz]'\nset title '%s'\nset "
               "ylabel '%s'\nplot ", kPanel[k].title, kPanel[k].ylabel);
    for (int g = 0; g < groups; ++g) {
      sc_gnuplot_quote(s, data);
      fprintf(s, " index %d using 1:%d with points pt 7 lc %d title '%s', ",
              g, kPanel[k].meas, g + 1, k == 0 ? label[g] : "");
      sc_gnuplot_quote(s, data);
      fprintf(s, " index %d using 1:%d with lines lw 1.5 lc %d notitle%s", g,
              kPanel[k].fit, g + 1, g + 1 < groups ? ", " : "\n");
    }
    fputs("unset logscale x\n", s);
  }
  if (pb->nhistories) {
    fprintf(s, "set title 'loops'\nset xlabel 'x [m]'\nset ylabel 'f [N]'\n"
               "plot for [i=%d:%d] ", groups, groups + (int)pb->nhistories - 1);
    sc_gnuplot_quote(s, data);
    fprintf(s, " index i using 1:2 with lines lw 3 lc rgb '#b0b0b0' notitle, "
               "for [i=%d:%d] ", groups, groups + (int)pb->nhistories - 1);
    sc_gnuplot_quote(s, data);
    fputs(" index i using 1:3 with lines lw 1 lc rgb '#1f4e99' notitle\n", s);
  }
  fputs("unset multiplot\n", s);
  fclose(s);
  ok = sc_gnuplot_run(script, err);
  free(script);
  free(label);
  unlink(data);
  return ok;
}

// The warnings a user must read: the law does not describe the data, and
// parameters the data do not pin down.
static void warn(const scFitProblem *pb, const scFitResult *r) {
  if (r->misfit) {
    fprintf(stderr, "sidcar fit: warning: the SID law does not describe "
                    "these data: the RMS residual is %.3g %% (more than "
                    "%.0f %%)", 100.0 * r->rms, 100.0 * SC_FIT_MISFIT);
    if (pb->npoints && fabs(r->loss_slope) > 0.1)
      fprintf(stderr, "; the measured loss factor changes with frequency "
                      "(d ln tg / d ln f = %.2f; SID's hardly does, a "
                      "viscous damper's has 1): a rate-dependent material?",
              r->loss_slope);
    fputc('\n', stderr);
  }
  double fmin_hz = INFINITY;
  for (size_t i = 0; i < pb->npoints; ++i)
    fmin_hz = fmin(fmin_hz, pb->points[i].freq_hz);
  for (int i = 0; i < r->nparam; ++i) {
    const scFitParam *q = &r->param[i];
    if (q->fixed || q->identifiability == 0) continue;
    fprintf(stderr, "sidcar fit: warning: %s is %s by these data", q->name,
            q->identifiability == 1 ? "only weakly determined"
                                    : "not determined at all");
    if (strncmp(q->name, "omega", 5) == 0 && isfinite(fmin_hz))
      fprintf(stderr, " (it is %.2g of the lowest test frequency, 2 pi %g "
                      "Hz: it shows only near it)",
              q->value / (2.0 * M_PI * fmin_hz), fmin_hz);
    fputs("; --fix it if it is known\n", stderr);
  }
}

int sc_cmd_fit(int argc, char **argv) {
  FitArgs a;
  memset(&a, 0, sizeof a);
  a.table_nodes = 9;
  a.samples = 512;
  a.joint = "JOINT";
  scOption options[SC_MAX_OPTIONS];
  scCommandSpec spec;
  make_spec(&a, options, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scError err = {{0}};
  int rc = SC_EXIT_USAGE;
  scFitPoint *points = NULL;
  size_t npoints = 0;
  Histories H;
  memset(&H, 0, sizeof H);
  scOutputFile json, png;
  memset(&json, 0, sizeof json);
  memset(&png, 0, sizeof png);
  scFitProblem pb;
  memset(&pb, 0, sizeof pb);
  scFitResult result;
  memset(&result, 0, sizeof result);
  bool have_result = false;

  if (!a.sine && !a.history) {
    sc_error_set(&err, "give the data: --sine FILE and/or --history FILE");
    goto done;
  }
  if (sc_options_given(&spec, "from") && !a.history) {
    sc_error_set(&err, "option --from needs --history");
    goto done;
  }
  if (!isfinite(a.from)) {
    sc_error_set(&err, "option --from must be finite");
    goto done;
  }
  pb.backbone = (scFitBackbone)a.backbone;
  pb.scheme = kSchemeValue[a.scheme];
  pb.stiffness = a.stiffness == 0 ? SC_SID_SECANT : SC_SID_TANGENT;
  pb.omega2_free = a.omega2 == 1;
  bool table = pb.backbone == SC_FIT_TABLE;
  if (!table && (a.table_x || sc_options_given(&spec, "table-nodes"))) {
    sc_error_set(&err, "option --%s needs --backbone table",
                 a.table_x ? "table-x" : "table-nodes");
    goto done;
  }
  if (a.table_x && sc_options_given(&spec, "table-nodes")) {
    sc_error_set(&err, "option --table-nodes cannot be used with --table-x "
                       "(it gives the nodes)");
    goto done;
  }
  if (a.table_nodes != floor(a.table_nodes) || a.table_nodes < 2 ||
      a.table_nodes > SC_FIT_TABLE_MAX) {
    sc_error_set(&err, "option --table-nodes must be a whole number 2..%d "
                       "(got %g)", SC_FIT_TABLE_MAX, a.table_nodes);
    goto done;
  }
  pb.ntable = table ? (size_t)a.table_nodes : 0;
  if (table && a.table_x && !parse_table_x(a.table_x, &pb, &err)) goto done;
  if (a.samples != floor(a.samples) || a.samples < 16 || a.samples > 65536) {
    sc_error_set(&err, "option --samples-per-cycle must be a whole number "
                       "16..65536 (got %g)", a.samples);
    goto done;
  }
  pb.samples_per_cycle = (int)a.samples;
  if (sc_options_given(&spec, "max-evals")) {
    if (a.max_evals != floor(a.max_evals) || a.max_evals < 1 ||
        a.max_evals > 1e7) {
      sc_error_set(&err, "option --max-evals must be a whole number 1..1e7 "
                         "(got %g)", a.max_evals);
      goto done;
    }
    pb.max_evaluations = (int)a.max_evals;
  }
  if (a.sine && !read_sine(a.sine, &points, &npoints, &err)) goto done;
  if (a.history && !read_histories(a.history, a.from, &H, &err)) goto done;
  pb.points = points;
  pb.npoints = npoints;
  pb.histories = H.h;
  pb.nhistories = H.n;
  scFitParam params[SC_FIT_MAX_PARAMS];
  int np = sc_fit_parameters(&pb, params);
  if (!apply_list("start", a.start, params, np, &err) ||
      !apply_list("fix", a.fix, params, np, &err) ||
      !apply_list("bound", a.bound, params, np, &err))
    goto done;
  if (a.json && !sc_output_open(&json, a.json, "json", &err)) goto done;
  if (a.plot) {
    if (!sc_output_open(&png, a.plot, "plot", &err)) goto done;
    fclose(png.fp); // gnuplot writes the file itself
    png.fp = NULL;
  }
  fprintf(stdout, "sidcar fit: %zu sine tests, %zu histories; backbone %s, "
                  "scheme %s, %s stiffness\n",
          pb.npoints, pb.nhistories, sc_fit_backbone_names[pb.backbone],
          sc_sid_scheme_name(pb.scheme), sc_sid_stiffness_name(pb.stiffness));
  if (!sc_fit_run(&pb, params, np, &result, &err)) goto done;
  have_result = true;
  rc = SC_EXIT_FAILED;
  print_result(stdout, &pb, &result, a.joint);
  fflush(stdout);
  warn(&pb, &result);
  if (a.json) {
    write_json(json.fp, &pb, &result);
    if (!sc_output_commit(&json, &err)) goto done;
  }
  if (a.plot) {
    if (!plot(&pb, &result, png.tmp_path, &err)) goto done;
    if (!sc_output_commit(&png, &err)) goto done;
  }
  if (!result.converged) {
    sc_error_set(&err, "the fit did not converge in %d evaluations (raise "
                       "--max-evals, or give --start values, --bound or "
                       "--fix); the last values are printed above",
                 result.evaluations);
    goto done;
  }
  rc = SC_EXIT_OK;

done:
  if (rc != SC_EXIT_OK) {
    sc_output_discard(&json);
    sc_output_discard(&png);
    fprintf(stderr, "sidcar fit: %s\n", err.message);
  }
  if (have_result) sc_fit_result_free(&pb, &result);
  free(points);
  histories_free(&H);
  return rc;
}
