// sidcar rig: one SID element driven by an imposed displacement, like an
// elastomer test machine (the paper's appendix is the default experiment).
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "commands.h"
#include "gnuplot.h"
#include "options.h"
#include "sidcar/output_file.h"
#include "sidcar/rig.h"
#include "sidcar/table_file.h"

// More samples than this is a mistake in --duration or --rate, not a test.
static const double kMaxSamples = 5e7;

typedef struct RigArgs {
  const char *input, *curve, *output, *plot;
  double freq, amp, offset, ramp, duration, rate;
  double k, loss, omega1, omega2, ks, steady_from, states;
  double stop_gap, stop_coef, stop_exp;
  double rebound_gap, rebound_coef, rebound_exp;
  int stiffness, scheme;
  bool summary;
} RigArgs;

#define NUM(name, field, unit, def, help) \
  SC_OPT_NUM(name, &a->field, unit, def, help)

static void make_spec(RigArgs *a, scOption *opt, size_t cap,
                      scCommandSpec *spec) {
  scOption table[] = {
      {"input", SC_OPT_STRING, &a->input, "", "none (use the generator)",
       "displacement history, columns t [s], x [m]", NULL, false, NULL},
      NUM("freq", freq, "Hz", "required without --input",
          "generator: sine frequency"),
      NUM("amp", amp, "m", "required without --input",
          "generator: sine amplitude"),
      NUM("offset", offset, "m", "0", "generator: static offset (preload)"),
      NUM("ramp", ramp, "s", "0 (no ramp)",
          "generator: amplitude rises linearly over this time"),
      NUM("duration", duration, "s", "required without --input",
          "generator: length of the record"),
      NUM("rate", rate, "Hz", "required without --input",
          "generator: samples per second, t = i/rate, i = 1..N"),
      NUM("k", k, "N/m", "required without --curve", "linear stiffness"),
      NUM("loss", loss, "-", "required", "loss factor tg(phi)"),
      NUM("omega1", omega1, "1/s", "required",
          "strain-integral high-pass omega_1, eq. (11)"),
      NUM("omega2", omega2, "1/s", "= omega1 (eq. 26)",
          "moving-average rate omega_2, eq. (19); 0 = no moving average"),
      NUM("stop-gap", stop_gap, "m", "no stop",
          "compression stop: free travel, force for x > gap"),
      NUM("stop-coef", stop_coef, "N/m^p", "required with --stop-gap",
          "compression stop: c in c*(x-gap)^p"),
      NUM("stop-exp", stop_exp, "-", "2", "compression stop: exponent p"),
      NUM("rebound-gap", rebound_gap, "m", "no stop",
          "rebound stop: free travel, force for x < -gap"),
      NUM("rebound-coef", rebound_coef, "N/m^p", "required with --rebound-gap",
          "rebound stop: c in -c*(-x-gap)^p"),
      NUM("rebound-exp", rebound_exp, "-", "2", "rebound stop: exponent p"),
      {"curve", SC_OPT_STRING, &a->curve, "", "none (use --k and stops)",
       "tabulated backbone, columns x [m], f [N] (monotone cubic)", NULL,
       false, NULL},
      {"stiffness", SC_OPT_CHOICE, &a->stiffness, "", "secant",
       "stiffness that drives the damping", sc_sid_stiffness_names, false, NULL},
      NUM("ks", ks, "N/m", "required with --stiffness fixed",
          "fixed damping stiffness"),
      {"scheme", SC_OPT_CHOICE, &a->scheme, "", "exact",
       "the law: exact or paper (the appendix's Euler) integrate the "
       "paper's y and z; reversal restarts y at major reversals (free "
       "motion, docs/sid.md); tracking divides k tg v by the tracked "
       "frequency, at least omega1 (free motion, the vehicles' law); ladder "
       "is the competitor, a Prony ladder fitted over the band "
       "omega1..omega2", sc_sid_scheme_names, false, NULL},
      NUM("states", states, "-", "8", "scheme ladder: its arms, 1..16"),
      {"output", SC_OPT_STRING, &a->output, "", "standard output",
       "CSV t[s],x[m],v[m/s],f[N]", NULL, false, NULL},
      {"summary", SC_OPT_FLAG, &a->summary, "", "off",
       "print loop energy, |K*|, loss angle of the steady cycles, and ISD's "
       "(to stdout, or stderr when the CSV goes to stdout)", NULL, false, NULL},
      NUM("steady-from", steady_from, "s",
          "end of --ramp, else half the record",
          "summary: analyse the whole cycles after this time"),
      {"plot", SC_OPT_STRING, &a->plot, "", "none",
       "PNG of x(t) and the hysteresis loop f(x), through gnuplot", NULL,
       false, NULL},
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  (void)cap;
  memcpy(opt, table, sizeof table);
  static const char *no_positional[1];
  spec->name = "rig";
  spec->usage = "sidcar rig (--input FILE | --freq HZ --amp M --duration S "
                "--rate HZ) --loss TGPHI --omega1 1/S (--k N/M | --curve FILE) "
                "[options]";
  spec->summary =
      "Drives one SID element with an imposed displacement x(t), as the\n"
      "paper's appendix does: v is the forward difference of the samples, and\n"
      "the force row i is computed from sample i. One CSV row per sample except\n"
      "the last. The paper's example:\n"
      "  sidcar rig --freq 20 --amp 0.1 --ramp 0.5 --duration 1 --rate 4096 \\\n"
      "    --k 63165.468 --loss 0.4 --omega1 0.2 --omega2 1e-4 \\\n"
      "    --stop-gap 0.03 --stop-coef 2e6 --scheme paper --summary";
  spec->options = opt;
  spec->positional = no_positional;
  spec->max_positional = 0;
}

// Fills t, x (n samples) from --input or from the generator.
static bool make_input(scCommandSpec *spec, const RigArgs *a, double **t,
                       double **x, size_t *n, scError *err) {
  static const char *const gen[] = {"freq", "amp", "offset", "ramp",
                                    "duration", "rate"};
  if (a->input) {
    for (size_t i = 0; i < sizeof gen / sizeof gen[0]; ++i) {
      if (sc_options_given(spec, gen[i])) {
        sc_error_set(err, "option --%s belongs to the generator; it cannot "
                          "be used with --input", gen[i]);
        return false;
      }
    }
    static const char *const names[] = {"t", "x"};
    scTable tab;
    if (!sc_table_read(a->input, 2, names, true, 2, &tab, err)) return false;
    *n = tab.rows;
    *t = malloc(tab.rows * sizeof **t);
    *x = malloc(tab.rows * sizeof **x);
    if (!*t || !*x) {
      sc_table_free(&tab);
      sc_error_set(err, "%s: out of memory", a->input);
      return false;
    }
    sc_table_column(&tab, 0, *t);
    sc_table_column(&tab, 1, *x);
    sc_table_free(&tab);
    return true;
  }
  static const char *const required[] = {"freq", "amp", "duration", "rate"};
  for (size_t i = 0; i < sizeof required / sizeof required[0]; ++i) {
    if (!sc_options_given(spec, required[i])) {
      sc_error_set(err, "option --%s is required (give --input FILE, or the "
                        "generator --freq --amp --duration --rate)",
                   required[i]);
      return false;
    }
  }
  if (!(a->freq > 0.0)) {
    sc_error_set(err, "option --freq must be > 0 (got %g)", a->freq);
    return false;
  }
  const struct { const char *name; double value; bool ok; } checks[] = {
      {"rate", a->rate, a->rate > 0.0},
      {"duration", a->duration, a->duration > 0.0},
      {"ramp", a->ramp, a->ramp >= 0.0},
  };
  for (size_t i = 0; i < sizeof checks / sizeof checks[0]; ++i) {
    if (!checks[i].ok) {
      sc_error_set(err, "option --%s must be %s (got %g)", checks[i].name,
                   i == 2 ? ">= 0" : "> 0", checks[i].value);
      return false;
    }
  }
  scRigSine g = {a->freq, a->amp, a->offset, a->ramp, a->duration, a->rate};
  double count = round(a->duration * a->rate);
  if (count < 2.0 || count > kMaxSamples) {
    sc_error_set(err, "options --duration and --rate give %.0f samples; "
                      "need 2 to %.0f", count, kMaxSamples);
    return false;
  }
  *n = sc_rig_sine_count(&g);
  *t = malloc(*n * sizeof **t);
  *x = malloc(*n * sizeof **x);
  if (!*t || !*x) {
    sc_error_set(err, "out of memory for %zu samples", *n);
    return false;
  }
  sc_rig_sine_fill(&g, *t, *x);
  return true;
}

static bool make_stop(scCommandSpec *spec, const char *side, double gap,
                      double coef, double exp, scStop *stop, scError *err) {
  char gap_name[32], coef_name[32], exp_name[32];
  snprintf(gap_name, sizeof gap_name, "%s-gap", side);
  snprintf(coef_name, sizeof coef_name, "%s-coef", side);
  snprintf(exp_name, sizeof exp_name, "%s-exp", side);
  bool g = sc_options_given(spec, gap_name), c = sc_options_given(spec, coef_name);
  if (!g && !c && !sc_options_given(spec, exp_name)) return true;
  if (!g && !c) {
    sc_error_set(err, "option --%s needs --%s and --%s", exp_name, gap_name,
                 coef_name);
    return false;
  }
  if (!g || !c) {
    sc_error_set(err, "option --%s needs --%s too", g ? gap_name : coef_name,
                 g ? coef_name : gap_name);
    return false;
  }
  stop->enabled = true;
  stop->gap = gap;
  stop->coef = coef;
  stop->exponent = exp;
  if (!(coef >= 0.0)) {
    sc_error_set(err, "option --%s must be >= 0 (got %g)", coef_name, coef);
    return false;
  }
  if (!(exp >= 1.0)) {
    sc_error_set(err, "option --%s must be >= 1 (got %g)", exp_name, exp);
    return false;
  }
  return true;
}

// Reads the element's options into p: presence rules here (what is
// required, what goes together), defaults and value checks in the SID
// layer (sid.h), its messages naming the option.
static bool make_params(scCommandSpec *spec, const RigArgs *a, scSidParams *p,
                        scError *err) {
  static const char *const named[] = {"loss", "omega1"};
  for (size_t i = 0; i < 2; ++i) {
    if (!sc_options_given(spec, named[i])) {
      sc_error_set(err, "option --%s is required", named[i]);
      return false;
    }
  }
  p->loss = a->loss;
  p->omega1 = a->omega1;
  p->omega2 = a->omega2; // SC_SID_UNSET unless given
  p->stiffness = (scSidStiffness)a->stiffness;
  p->scheme = (scSidScheme)a->scheme;
  p->fixed_ks = a->ks;
  if (sc_options_given(spec, "states")) {
    if (p->scheme != SC_SID_LADDER) {
      sc_error_set(err, "option --states needs --scheme ladder");
      return false;
    }
    if (a->states != floor(a->states) || !(a->states >= 1) ||
        a->states > SC_SID_LADDER_MAX) {
      sc_error_set(err, "option --states must be a whole number 1..%d (got "
                   "%g)", SC_SID_LADDER_MAX, a->states);
      return false;
    }
    p->states = (int)a->states;
  }
  bool fixed = (p->stiffness == SC_SID_FIXED);
  if (fixed != sc_options_given(spec, "ks")) {
    sc_error_set(err, fixed ? "option --stiffness fixed needs --ks"
                            : "option --ks needs --stiffness fixed");
    return false;
  }
  static const char *const analytic[] = {
      "k", "stop-gap", "stop-coef", "stop-exp",
      "rebound-gap", "rebound-coef", "rebound-exp"};
  if (a->curve) {
    for (size_t i = 0; i < sizeof analytic / sizeof analytic[0]; ++i) {
      if (sc_options_given(spec, analytic[i])) {
        sc_error_set(err, "option --%s cannot be used with --curve (the "
                          "table is the whole backbone)", analytic[i]);
        return false;
      }
    }
    static const char *const names[] = {"x", "f"};
    scTable tab;
    if (!sc_table_read(a->curve, 2, names, true, 2, &tab, err)) return false;
    double *xs = malloc(tab.rows * sizeof *xs);
    double *fs = malloc(tab.rows * sizeof *fs);
    bool ok = xs && fs;
    if (ok) {
      sc_table_column(&tab, 0, xs);
      sc_table_column(&tab, 1, fs);
      ok = sc_curve_table(&p->curve, xs, fs, tab.rows, err);
      if (!ok) sc_error_prefix(err, a->curve);
    } else {
      sc_error_set(err, "%s: out of memory", a->curve);
    }
    free(xs);
    free(fs);
    sc_table_free(&tab);
    if (!ok) return false;
  } else {
    if (!sc_options_given(spec, "k")) {
      sc_error_set(err, "option --k is required (or give --curve FILE)");
      return false;
    }
    p->curve = sc_curve_linear(a->k);
    if (!make_stop(spec, "stop", a->stop_gap, a->stop_coef, a->stop_exp,
                   &p->curve.compression, err) ||
        !make_stop(spec, "rebound", a->rebound_gap, a->rebound_coef,
                   a->rebound_exp, &p->curve.rebound, err))
      return false;
  }
  sc_sid_fill_defaults(p);
  return sc_sid_validate_as(p, "option --", "", err);
}

static bool write_csv(FILE *out, const double *t, const double *x,
                      const double *v, const double *f, size_t rows,
                      bool header) {
  if (header) fputs("t[s],x[m],v[m/s],f[N]\n", out);
  for (size_t i = 0; i < rows; ++i)
    fprintf(out, "%.17g,%.17g,%.17g,%.17g\n", t[i], x[i], v[i], f[i]);
  return !ferror(out);
}

static bool plot(const RigArgs *a, const scSidParams *p, const char *png_tmp,
                 const double *t, const double *x, const double *v,
                 const double *f, size_t rows, scError *err) {
  char data[] = "/tmp/sidcar-rig-XXXXXX";
  int fd = mkstemp(data);
  FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (!fp) {
    sc_error_set(err, "--plot: cannot create a temporary data file");
    return false;
  }
  bool ok = write_csv(fp, t, x, v, f, rows, false);
  ok = (fclose(fp) == 0) && ok;
  char *script = NULL;
  size_t len = 0;
  FILE *s = open_memstream(&script, &len);
  if (!ok || !s) {
    unlink(data);
    sc_error_set(err, "--plot: cannot write the temporary data file");
    return false;
  }
  char title[256];
  if (a->input)
    snprintf(title, sizeof title, "SID rig: %s", a->input);
  else
    snprintf(title, sizeof title, "SID rig: %g Hz, amplitude %g m", a->freq,
             a->amp);
  char params[256];
  snprintf(params, sizeof params,
           "tg(phi) = %g, omega1 = %g 1/s, omega2 = %g 1/s, %s stiffness, "
           "%s scheme", p->loss, p->omega1, p->omega2,
           sc_sid_stiffness_name(p->stiffness), sc_sid_scheme_name(p->scheme));
  fputs("set terminal pngcairo size 1400,600 font 'sans,11'\nset output ", s);
  sc_gnuplot_quote(s, png_tmp);
  fputs("\nset datafile separator ','\nset grid\nset multiplot layout 1,2 "
        "title ", s);
  char full[600];
  snprintf(full, sizeof full, "%s\\n%s", title, params);
  fprintf(s, "\"%s\"\n", full);
  fputs("set title 'imposed displacement'\nset xlabel 't [s]'\n"
        "set ylabel 'x [m]'\nplot ", s);
  sc_gnuplot_quote(s, data);
  fputs(" using 1:2 with lines lw 1.5 lc rgb '#c0392b' notitle\n"
        "set title 'hysteresis loop'\nset xlabel 'x [m]'\n"
        "set ylabel 'f [N]'\nplot ", s);
  sc_gnuplot_quote(s, data);
  fputs(" using 2:4 with lines lw 1.2 lc rgb '#1f4e99' notitle\n"
        "unset multiplot\n", s);
  fclose(s);
  ok = sc_gnuplot_run(script, err);
  free(script);
  unlink(data);
  return ok;
}

static void print_summary(FILE *out, const scRigSummary *s) {
  fprintf(out,
          "steady cycles            %zu (t = %.6g .. %.6g s)\n"
          "frequency [Hz]           %.6g\n"
          "mean displacement [m]    %.6g\n"
          "amplitude X [m]          %.6g\n"
          "                         %-14s %s\n"
          "loop energy [J]          %-14.6g %.6g\n"
          "dynamic stiffness [N/m]  %-14.6g %.6g\n"
          "loss angle [deg]         %-14.6g %.6g\n"
          "ISD stiffness k [N/m]    %.6g (first harmonic of the backbone)\n",
          s->cycles, s->t_begin, s->t_end, s->frequency_hz, s->mean,
          s->amplitude, "SID", "ISD (k (1 + j tg phi))", s->loop_energy,
          s->isd_loop_energy, s->dynamic_stiffness, s->isd_dynamic_stiffness,
          s->loss_angle_deg, s->isd_loss_angle_deg, s->isd_stiffness);
}

int sc_cmd_rig(int argc, char **argv) {
  RigArgs a;
  memset(&a, 0, sizeof a);
  a.stop_exp = 2.0;
  a.rebound_exp = 2.0;
  a.omega2 = SC_SID_UNSET; // = omega1 (eq. 26) unless given
  scOption options[SC_MAX_OPTIONS];
  scCommandSpec spec;
  make_spec(&a, options, sizeof options, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scError err = {{0}};

  int rc = SC_EXIT_USAGE;
  double *t = NULL, *x = NULL, *v = NULL, *f = NULL;
  size_t n = 0;
  scSidParams p = sc_sid_default(0.0, 0.0, 0.0);
  scOutputFile csv, png;
  memset(&csv, 0, sizeof csv);
  memset(&png, 0, sizeof png);
  if (!make_input(&spec, &a, &t, &x, &n, &err) ||
      !make_params(&spec, &a, &p, &err))
    goto done;
  if (a.output && !sc_output_open(&csv, a.output, "output", &err)) goto done;
  if (a.plot) {
    if (!sc_output_open(&png, a.plot, "plot", &err)) goto done;
    fclose(png.fp); // gnuplot writes the file itself
    png.fp = NULL;
  }
  v = malloc((n - 1) * sizeof *v);
  f = malloc((n - 1) * sizeof *f);
  if (!v || !f) {
    sc_error_set(&err, "out of memory for %zu samples", n);
    rc = SC_EXIT_FAILED;
    goto done;
  }
  if (!sc_rig_drive(&p, t, x, n, v, f, NULL, &err)) goto done;
  // A result that is not finite is a failed run, never a file of inf.
  for (size_t i = 0; i + 1 < n; ++i) {
    if (isfinite(v[i]) && isfinite(f[i])) continue;
    sc_error_set(&err, "row %zu (t = %.9g s, x = %.9g m): the %s is not "
                       "finite: the displacement or its rate is beyond what "
                       "the element's law can take (the run failed)", i + 1,
                 t[i], x[i], isfinite(v[i]) ? "force" : "velocity");
    rc = SC_EXIT_FAILED;
    goto done;
  }

  scRigSummary summary;
  if (a.summary) {
    double from = sc_options_given(&spec, "steady-from") ? a.steady_from
                  : (!a.input && a.ramp > 0.0)
                      ? a.ramp : t[0] + 0.5 * (t[n - 1] - t[0]);
    if (!sc_rig_analyze(&p, t, x, f, n, from, a.input ? 0.0 : a.freq,
                        &summary, &err)) {
      sc_error_prefix(&err, "--summary");
      goto done;
    }
  }
  rc = SC_EXIT_FAILED;
  if (a.plot && !plot(&a, &p, png.tmp_path, t, x, v, f, n - 1, &err))
    goto done;
  FILE *out = a.output ? csv.fp : stdout;
  if (!write_csv(out, t, x, v, f, n - 1, true)) {
    sc_error_set(&err, "cannot write the CSV output");
    goto done;
  }
  if (a.output && !sc_output_commit(&csv, &err)) goto done;
  if (a.plot && !sc_output_commit(&png, &err)) goto done;
  if (a.summary) print_summary(a.output ? stdout : stderr, &summary);
  rc = SC_EXIT_OK;

done:
  if (rc != SC_EXIT_OK) {
    sc_output_discard(&csv);
    sc_output_discard(&png);
    fprintf(stderr, "sidcar rig: %s\n", err.message);
  }
  sc_curve_release(&p.curve);
  free(t);
  free(x);
  free(v);
  free(f);
  return rc;
}
