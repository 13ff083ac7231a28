// A sweep's merged table, sensitivities and plots (see sweep_table.h).
#include "sweep_table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <json-c/json.h>
#include <lapacke.h>

#include "gnuplot.h"
#include "sidcar/hdf5_writer.h"
#include "sidcar/output_file.h"

const char *const sweep_status_names[6] = {"ok", "diverged", "failed",
                                           "timeout", "interrupted",
                                           "pending"};

static int status_index(const char *s) {
  for (int k = 0; k < 6; ++k)
    if (strcmp(s, sweep_status_names[k]) == 0) return k;
  return 5;
}

static double json_num(json_object *o) {
  if (!o) return NAN;
  if (json_object_is_type(o, json_type_double) ||
      json_object_is_type(o, json_type_int))
    return json_object_get_double(o);
  if (json_object_is_type(o, json_type_boolean))
    return json_object_get_boolean(o) ? 1.0 : 0.0;
  return NAN; // null (a non-finite value) or not a number
}

// "settle.simulated_s" in the summary.
static double summary_field(json_object *js, const char *path) {
  char buf[200];
  snprintf(buf, sizeof buf, "%s", path);
  json_object *at = js;
  for (char *part = strtok(buf, "."); part && at; part = strtok(NULL, ".")) {
    json_object *next = NULL;
    if (!json_object_object_get_ex(at, part, &next)) return NAN;
    at = next;
  }
  return json_num(at);
}

// Accumulates a channel over the rows of a window.
typedef struct Acc {
  int col;      // column in channels.csv, -1 none
  double n, sum, sumsq, max, min, peak;
} Acc;

static double acc_value(const Acc *a, SweepStat stat) {
  if (a->n == 0) return NAN;
  switch (stat) {
  case STAT_RMS: return sqrt(a->sumsq / a->n);
  case STAT_PEAK: return a->peak;
  case STAT_MAX: return a->max;
  case STAT_MIN: return a->min;
  case STAT_MEAN: return a->sum / a->n;
  case STAT_P2P: return a->max - a->min;
  case STAT_STD: { // RMS about the mean: the alternating part
    double mean = a->sum / a->n;
    return sqrt(fmax(0.0, a->sumsq / a->n - mean * mean));
  }
  default: return NAN;
  }
}

// Stats the summary does not hold: from channels.csv.
static bool from_csv(SweepStat st) { return st == STAT_MEAN || st == STAT_STD; }

// Splits a CSV line (numbers only) in place: field starts in f[0..cap).
static int split(char *line, char **f, int cap) {
  int n = 0;
  for (char *p = line; n < cap;) {
    f[n++] = p;
    p = strchr(p, ',');
    if (!p) break;
    *p++ = 0;
  }
  return n;
}

// The metrics over channels.csv that the summary does not hold (windows,
// means): one pass over the rows.
static bool csv_metrics(const SweepSpec *s, const char *dir, double *out) {
  bool need = false;
  for (int m = 0; m < s->nmetric; ++m)
    need |= s->metric[m].channel &&
            (s->metric[m].window || from_csv(s->metric[m].stat));
  if (!need) return true;
  char path[PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/channels.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return false;
  Acc *acc = calloc((size_t)s->nmetric, sizeof *acc);
  char *line = NULL, **field = NULL;
  size_t cap = 0;
  int ncol = 0;
  bool ok = acc != NULL;
  if (ok && getline(&line, &cap, f) > 0) {
    line[strcspn(line, "\r\n")] = 0;
    for (char *c = line; *c; ++c) ncol += *c == ',';
    ++ncol;
    field = calloc((size_t)ncol, sizeof *field);
    ok = field != NULL;
    int got = ok ? split(line, field, ncol) : 0;
    for (int m = 0; ok && m < s->nmetric; ++m) {
      acc[m].col = -1;
      acc[m].max = -INFINITY, acc[m].min = INFINITY;
      for (int c = 0; s->metric[m].channel && c < got; ++c)
        if (strcmp(field[c], s->metric[m].channel) == 0) acc[m].col = c;
    }
  } else {
    ok = false;
  }
  while (ok && getline(&line, &cap, f) > 0) {
    if (split(line, field, ncol) != ncol) continue;
    double t = strtod(field[0], NULL);
    for (int m = 0; m < s->nmetric; ++m) {
      const SweepMetric *x = &s->metric[m];
      if (acc[m].col < 0 || (x->window && (t < x->t0 || t > x->t1)))
        continue;
      double v = strtod(field[acc[m].col], NULL);
      Acc *a = &acc[m];
      a->n += 1;
      a->sum += v;
      a->sumsq += v * v;
      a->max = fmax(a->max, v);
      a->min = fmin(a->min, v);
      a->peak = fmax(a->peak, fabs(v));
    }
  }
  for (int m = 0; ok && m < s->nmetric; ++m)
    if (s->metric[m].channel &&
        (s->metric[m].window || from_csv(s->metric[m].stat)))
      out[m] = acc_value(&acc[m], s->metric[m].stat);
  free(line);
  free(field);
  free(acc);
  fclose(f);
  return ok;
}

// Point i's metrics (NaN: not there) from its summary and channels.
static void point_metrics(const SweepSpec *s, const SweepPlan *p, int i,
                          double *out) {
  char dir[PATH_MAX], path[PATH_MAX + 32];
  sweep_point_dir(p, i, dir, sizeof dir);
  for (int m = 0; m < s->nmetric; ++m) out[m] = NAN;
  snprintf(path, sizeof path, "%s/summary.json", dir);
  json_object *js = json_object_from_file(path);
  if (!js) return;
  json_object *chans = NULL;
  json_object_object_get_ex(js, "channels", &chans);
  for (int m = 0; m < s->nmetric; ++m) {
    const SweepMetric *x = &s->metric[m];
    if (x->summary) {
      out[m] = summary_field(js, x->summary);
      continue;
    }
    if (x->window || from_csv(x->stat)) continue;
    json_object *c = NULL, *v = NULL, *v2 = NULL;
    if (!chans || !json_object_object_get_ex(chans, x->channel, &c)) continue;
    if (x->stat == STAT_P2P) {
      if (json_object_object_get_ex(c, "max", &v) &&
          json_object_object_get_ex(c, "min", &v2))
        out[m] = json_num(v) - json_num(v2);
    } else if (json_object_object_get_ex(c, sweep_stat_names[x->stat], &v)) {
      out[m] = json_num(v);
    }
  }
  json_object_put(js);
  csv_metrics(s, dir, out);
}

// A CSV field: as is, or quoted where it holds a comma or a quote.
static void csv_field(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void csv_number(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.9g", v);
}

// Least squares ln m = c + sum_j b_j ln p_j over the ok points where every
// value is > 0 (LAPACK dgelsy, rank-revealing): b_j, the normalised
// slope d ln m / d ln p_j, NaN where it is not determined. *used: the
// points; *r2 the fit's coefficient of determination.
static void sensitivities(const SweepSpec *s, const double *metric,
                          const bool *ok, int m, double *b, int *used,
                          double *r2) {
  int np = s->nparam, n = 0;
  int *col = calloc((size_t)np + 1, sizeof *col); // parameters that vary
  int k = 0;
  for (int j = 0; j < np; ++j) {
    b[j] = NAN;
    bool numeric = s->param[j].numeric;
    double first = NAN;
    bool varies = false, positive = true;
    for (int i = 0; numeric && i < s->npoint; ++i) {
      double v = strtod(s->value[i][j], NULL);
      positive &= v > 0.0;
      if (i == 0) first = v;
      else varies |= v != first;
    }
    if (numeric && varies && positive && col) col[k++] = j;
  }
  *used = 0;
  *r2 = NAN;
  double *a = calloc((size_t)s->npoint * (size_t)(k + 1) + 1, sizeof *a);
  double *y = calloc((size_t)s->npoint + 1, sizeof *y);
  if (!a || !y || !col) goto done;
  for (int i = 0; i < s->npoint; ++i) {
    double v = metric[(size_t)i * (size_t)s->nmetric + (size_t)m];
    if (!ok[i] || !(v > 0.0) || !isfinite(v)) continue;
    y[n] = log(v);
    a[(size_t)n * (size_t)(k + 1)] = 1.0; // row-major: a[n * (k + 1) + c]
    for (int c = 0; c < k; ++c)
      a[(size_t)n * (size_t)(k + 1) + (size_t)c + 1] =
          log(strtod(s->value[i][col[c]], NULL));
    ++n;
  }
  if (n < k + 2) goto done; // a slope needs a point more than unknowns
  {
    double *y0 = malloc((size_t)n * sizeof *y0);
    if (!y0) goto done;
    memcpy(y0, y, (size_t)n * sizeof *y0);
    lapack_int *jpvt = calloc((size_t)k + 1, sizeof *jpvt);
    lapack_int rank = 0;
    lapack_int info = jpvt ? LAPACKE_dgelsy(LAPACK_ROW_MAJOR, n, k + 1, 1, a,
                                            k + 1, y, 1, jpvt, 1e-10, &rank)
                           : -1;
    if (info == 0 && rank == k + 1) {
      for (int c = 0; c < k; ++c) b[col[c]] = y[c + 1];
      double mean = 0.0, ss = 0.0, res = 0.0;
      for (int i = 0; i < n; ++i) mean += y0[i];
      mean /= n;
      // residuals from the fit: y0 - A x, A rebuilt (dgelsy overwrote it)
      int r = 0;
      for (int i = 0; i < s->npoint; ++i) {
        double v = metric[(size_t)i * (size_t)s->nmetric + (size_t)m];
        if (!ok[i] || !(v > 0.0) || !isfinite(v)) continue;
        double fit = y[0];
        for (int c = 0; c < k; ++c)
          fit += y[c + 1] * log(strtod(s->value[i][col[c]], NULL));
        res += (y0[r] - fit) * (y0[r] - fit);
        ss += (y0[r] - mean) * (y0[r] - mean);
        ++r;
      }
      *r2 = ss > 0.0 ? 1.0 - res / ss : NAN;
      *used = n;
    }
    free(jpvt);
    free(y0);
  }
done:
  free(a);
  free(y);
  free(col);
}

// DIR/plots/METRIC.png: the metric over each numeric parameter, a panel
// each, the ok points.
static bool plot_metric(const SweepSpec *s, const char *data, int m,
                        const char *png, scError *err) {
  int panels = 0;
  for (int j = 0; j < s->nparam; ++j) panels += s->param[j].numeric;
  if (panels == 0) return true;
  char *script = NULL;
  size_t len = 0;
  FILE *g = open_memstream(&script, &len);
  if (!g) {
    sc_error_set(err, "out of memory");
    return false;
  }
  int cols = panels < 3 ? panels : 3, rows = (panels + cols - 1) / cols;
  fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ",
          420 * cols, 360 * rows + 40);
  sc_gnuplot_quote(g, png);
  fputs("\nset termoption noenhanced\nset datafile separator ','\n"
        "set grid\nset key off\nset format x '%.3g'\nset format y '%.4g'\n"
        "set xtics rotate by 30 right\n",
        g);
  const SweepMetric *x = &s->metric[m];
  char what[300];
  if (x->summary)
    snprintf(what, sizeof what, "summary %s", x->summary);
  else if (x->window)
    snprintf(what, sizeof what, "%s of %s over %g..%g s",
             sweep_stat_names[x->stat], x->channel, x->t0, x->t1);
  else
    snprintf(what, sizeof what, "%s of %s", sweep_stat_names[x->stat],
             x->channel);
  char title[700];
  snprintf(title, sizeof title, "%s = %s (%d points; the ok ones)", x->name,
           what, s->npoint);
  fprintf(g, "set multiplot layout %d,%d title ", rows, cols);
  sc_gnuplot_quote(g, title);
  fputc('\n', g);
  for (int j = 0; j < s->nparam; ++j) {
    if (!s->param[j].numeric) continue;
    fputs("set xlabel ", g);
    sc_gnuplot_quote(g, s->param[j].name);
    fputs("\nset ylabel ", g);
    sc_gnuplot_quote(g, s->metric[m].name);
    fputs("\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
          "plot ", g);
    sc_gnuplot_quote(g, data);
    // columns: parameters first, then the metrics (1-based)
    fprintf(g, " using %d:%d with points pt 7 ps 1.2 lc rgb '#1f4e99'\n",
            j + 1, s->nparam + m + 1);
  }
  fputs("unset multiplot\n", g);
  fclose(g);
  bool ok = script && sc_gnuplot_run(script, err);
  free(script);
  return ok;
}

// sweep.h5: the same table in HDF5 (sidcar/hdf5_writer.h): the datasets
// /point, /parameters/<name> (the value, NaN where it is not a number; the
// texts as the attribute `values`, the --set names it sets as `sets`) and
// /metrics/<name>; the statuses as the root's attribute `status`, the
// measured wall times and hosts apart as `measured_wall_s` and
// `measured_host`. Exact doubles where the CSV has 9 digits.
static bool write_h5(const SweepSpec *s, const SweepPlan *p,
                     const double *metric, const PointState *st,
                     scError *err) {
  int np = s->npoint, nm = s->nmetric, ncol = 1 + s->nparam + nm;
  char path[PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/sweep.h5", p->dir);
  char **names = calloc((size_t)ncol, sizeof *names);
  double *row = calloc((size_t)ncol, sizeof *row);
  char **texts = calloc((size_t)np + 1, sizeof *texts);
  double *wall = calloc((size_t)np + 1, sizeof *wall);
  bool good = names && row && texts && wall;
  for (int c = 0; good && c < ncol; ++c) {
    const char *base = c == 0 ? "point"
                       : c <= s->nparam ? s->param[c - 1].name
                                        : s->metric[c - 1 - s->nparam].name;
    const char *group = c == 0 ? "" : c <= s->nparam ? "parameters." : "metrics.";
    size_t len = strlen(group) + strlen(base) + 1;
    names[c] = malloc(len);
    if (!names[c]) good = false;
    else snprintf(names[c], len, "%s%s", group, base);
  }
  if (!good) sc_error_set(err, "out of memory");
  scH5Writer *w = good ? sc_h5_create(path, "output", ncol,
                                      (const char *const *)names, NULL, err)
                       : NULL;
  good = w != NULL;
  for (int i = 0; good && i < np; ++i) {
    row[0] = i;
    for (int j = 0; j < s->nparam; ++j) {
      char *end;
      double v = strtod(s->value[i][j], &end);
      row[1 + j] = end != s->value[i][j] && *end == 0 ? v : NAN;
    }
    for (int m = 0; m < nm; ++m)
      row[1 + s->nparam + m] = metric[(size_t)i * (size_t)nm + (size_t)m];
    good = sc_h5_row(w, row, err);
  }
  for (int j = 0; good && j < s->nparam; ++j) {
    for (int i = 0; i < np; ++i) texts[i] = s->value[i][j];
    good = sc_h5_attr_texts(w, 1 + j, "values", np, texts, err) &&
           sc_h5_attr_texts(w, 1 + j, "sets", s->param[j].nset,
                            s->param[j].set, err);
  }
  for (int i = 0; i < np; ++i) texts[i] = (char *)st[i].status;
  if (good) good = sc_h5_attr_texts(w, -1, "status", np, texts, err);
  for (int i = 0; i < np; ++i) texts[i] = (char *)st[i].host;
  for (int i = 0; i < np; ++i) wall[i] = st[i].wall_s;
  if (good)
    good = sc_h5_attr_texts(w, -1, "measured_host", np, texts, err) &&
           sc_h5_attr_doubles(w, -1, "measured_wall_s", np, wall, err) &&
           sc_h5_commit(w, err);
  sc_h5_destroy(w);
  for (int c = 0; names && c < ncol; ++c) free(names[c]);
  free(names);
  free(row);
  free(texts);
  free(wall);
  return good;
}

bool sweep_table_write(const SweepSpec *s, const SweepPlan *p, bool plots,
                       FILE *out, int counts[6], scError *err) {
  int np = s->npoint, nm = s->nmetric;
  double *metric = calloc((size_t)np * (size_t)(nm + 1) + 1, sizeof *metric);
  bool *ok = calloc((size_t)np + 1, sizeof *ok);
  PointState *st = calloc((size_t)np + 1, sizeof *st);
  int count[6] = {0};
  bool good = metric && ok && st;
  if (!good) sc_error_set(err, "out of memory");
  for (int i = 0; good && i < np; ++i) {
    sweep_point_state(p, i, &st[i]);
    count[status_index(st[i].status)]++;
    ok[i] = strcmp(st[i].status, "ok") == 0;
    double *row = &metric[(size_t)i * (size_t)nm];
    for (int m = 0; m < nm; ++m) row[m] = NAN;
    if (ok[i]) point_metrics(s, p, i, row);
  }
  // sweep.csv: the point, its parameters, status and metrics; the
  // measured columns (wall time, host) last.
  char path[PATH_MAX + 32];
  scOutputFile csv;
  snprintf(path, sizeof path, "%s/sweep.csv", p->dir);
  if (good && (good = sc_output_open(&csv, path, "output", err))) {
    FILE *f = csv.fp;
    fputs("point", f);
    for (int j = 0; j < s->nparam; ++j) fputc(',', f), csv_field(f, s->param[j].name);
    fputs(",status", f);
    for (int m = 0; m < nm; ++m) fputc(',', f), csv_field(f, s->metric[m].name);
    fputs(",wall_s,host\n", f);
    for (int i = 0; i < np; ++i) {
      fprintf(f, "%d", i);
      for (int j = 0; j < s->nparam; ++j)
        fputc(',', f), csv_field(f, s->value[i][j]);
      fprintf(f, ",%s", st[i].status);
      for (int m = 0; m < nm; ++m)
        fputc(',', f), csv_number(f, metric[(size_t)i * (size_t)nm + (size_t)m]);
      fputc(',', f);
      if (isfinite(st[i].wall_s)) fprintf(f, "%.3f", st[i].wall_s);
      fputc(',', f);
      csv_field(f, st[i].host);
      fputc('\n', f);
    }
    good = sc_output_commit(&csv, err);
  }
  if (good) good = write_h5(s, p, metric, st, err);
  // sensitivities.csv: a row per metric, a column per parameter.
  scOutputFile sens;
  snprintf(path, sizeof path, "%s/sensitivities.csv", p->dir);
  double *b = calloc((size_t)s->nparam + 1, sizeof *b);
  if (good && !b) {
    sc_error_set(err, "out of memory");
    good = false;
  }
  if (good && (good = sc_output_open(&sens, path, "output", err))) {
    FILE *f = sens.fp;
    fputs("metric", f);
    for (int j = 0; j < s->nparam; ++j) fputc(',', f), csv_field(f, s->param[j].name);
    fputs(",points,r2\n", f);
    if (out) {
      fprintf(out, "sensitivities d ln(metric) / d ln(parameter) (least "
              "squares over the ok points):\n  %-24s", "metric");
      for (int j = 0; j < s->nparam; ++j) fprintf(out, " %12.12s", s->param[j].name);
      fprintf(out, " %7s %7s\n", "points", "r2");
    }
    for (int m = 0; m < nm; ++m) {
      int used;
      double r2;
      sensitivities(s, metric, ok, m, b, &used, &r2);
      csv_field(f, s->metric[m].name);
      for (int j = 0; j < s->nparam; ++j) fputc(',', f), csv_number(f, b[j]);
      fprintf(f, ",%d,", used);
      csv_number(f, r2);
      fputc('\n', f);
      if (out) {
        fprintf(out, "  %-24.24s", s->metric[m].name);
        for (int j = 0; j < s->nparam; ++j)
          if (isfinite(b[j])) fprintf(out, " %12.4g", b[j]);
          else fprintf(out, " %12s", "-");
        fprintf(out, " %7d %7.4g\n", used, r2);
      }
    }
    good = sc_output_commit(&sens, err);
  }
  // The plots read a table of the ok points (numbers only); one point
  // is no plot.
  if (good && plots && count[0] > 1) {
    char pdir[PATH_MAX + 32], data[PATH_MAX + 48];
    snprintf(pdir, sizeof pdir, "%s/plots", p->dir);
    if (mkdir(pdir, 0777) != 0 && errno != EEXIST) {
      sc_error_set(err, "cannot create %s: %s", pdir, strerror(errno));
      good = false;
    }
    snprintf(data, sizeof data, "%s/points.csv", pdir);
    FILE *f = good ? fopen(data, "w") : NULL;
    if (good && !f) {
      sc_error_set(err, "cannot write %s: %s", data, strerror(errno));
      good = false;
    }
    for (int i = 0; f && i < np; ++i) {
      if (!ok[i]) continue;
      for (int j = 0; j < s->nparam; ++j)
        fprintf(f, "%s%s", j ? "," : "",
                s->param[j].numeric ? s->value[i][j] : "0");
      for (int m = 0; m < nm; ++m) {
        fputc(',', f);
        csv_number(f, metric[(size_t)i * (size_t)nm + (size_t)m]);
      }
      fputc('\n', f);
    }
    if (f && fclose(f) != 0) good = false;
    for (int m = 0; good && m < nm; ++m) {
      char png[PATH_MAX + 300];
      snprintf(png, sizeof png, "%s/%s.png", pdir, s->metric[m].name);
      good = plot_metric(s, data, m, png, err);
    }
  }
  if (counts) memcpy(counts, count, sizeof count);
  free(b);
  free(metric);
  free(ok);
  free(st);
  return good;
}
