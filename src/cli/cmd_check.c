// sidcar check: loads a URDF with its sidcar: elements, reports what is
// wrong (exit 2) or summarises the model (exit 0). Warnings go to stderr;
// those that keep a file from being simulated say so.
#include <stdio.h>
#include <string.h>

#include "cli_model.h"
#include "commands.h"
#include "options.h"
#include "overrides.h"
#include "sidcar/model.h"
#ifdef SIDCAR_HAVE_SIM
#include "sidcar/recorder.h"
#include "sidcar/sim.h"
#endif

typedef struct CheckArgs {
  const char *package_path;
  bool channels;
  scOptList sets; // --set NAME=VALUE
} CheckArgs;

static void make_spec(CheckArgs *a, scOption *opt, size_t cap,
                      const char **positional, scCommandSpec *spec) {
  scOption table[] = {
      {"package-path", SC_OPT_STRING, &a->package_path, "",
       "$ROS_PACKAGE_PATH",
       "colon-separated directories for package://NAME/PATH meshes "
       "(DIR/NAME/PATH)", NULL, false, "DIRS"},
      {"channels", SC_OPT_FLAG, &a->channels, "", "off",
       "also list every column a run records (channels.csv's header)", NULL,
       false, NULL},
      {"set", SC_OPT_LIST, &a->sets, "", "none", sc_cli_set_help, NULL,
       false, "NAME=VALUE"},
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  (void)cap;
  memcpy(opt, table, sizeof table);
  spec->name = "check";
  spec->usage = "sidcar check FILE.urdf [--package-path DIRS] [--set NAME=VALUE ...]";
  spec->summary =
      "Loads a URDF file and its sidcar: extension elements (see\n"
      "docs/urdf-extensions.md), checks everything, and prints a summary:\n"
      "links, bodies after merging fixed joints, joints by type, degrees of\n"
      "freedom, SID elements, loops, gears, drives, and the mass of every\n"
      "body; the inputs a scenario can set (name, unit, range, start). "
      "Problems that do not make the file invalid (a missing mesh, a\n"
      "massless moving body) are warnings on stderr; those marked\n"
      "'blocks a run' keep `sidcar run` from simulating the file.\n"
      "Mesh paths: relative to the file's folder, file://PATH, or\n"
      "package://NAME/PATH found as DIR/NAME/PATH in the package path.\n"
      "Exit status: 0 valid (warnings or not), 2 invalid file or usage.";
  spec->options = opt;
  spec->positional = positional;
  spec->max_positional = 1;
}

static const char *joint_type(scJointType t) {
  static const char *const names[] = {"fixed",    "revolute", "continuous",
                                      "prismatic", "floating", "planar"};
  return (int)t >= 0 && (int)t < 6 ? names[t] : "?";
}

static void print_summary(FILE *out, const scModel *m) {
  fprintf(out, "robot           %s\n", m->name);
  fprintf(out, "links           %d\n", m->nlink);
  fprintf(out, "bodies          %d (links merged through fixed joints)\n",
          m->nbody);
  int count[6] = {0};
  for (int j = 0; j < m->njoint; ++j)
    if ((int)m->joint[j].type >= 0 && (int)m->joint[j].type < 6)
      count[m->joint[j].type]++;
  fprintf(out, "joints          %d", m->njoint);
  const char *sep = ":";
  for (int t = 0; t < 6; ++t) {
    if (!count[t]) continue;
    fprintf(out, "%s %s %d", sep, joint_type((scJointType)t), count[t]);
    sep = ",";
  }
  fprintf(out, "\ndof             %d (root %s)\n", sc_model_dof(m),
          sc_model_root_is_world(m) ? "'world': fixed ground"
                                    : "free: 6 of them");
  sc_model_describe_elements(m, out);
  fprintf(out, "body masses [kg] (each named by its root link)\n");
  double total = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    const scBody *B = &m->body[b];
    fprintf(out, "  %-24s %.6g%s\n", m->link[B->root_link].name, B->mass,
            B->is_world ? " (the fixed ground)" : "");
    total += B->mass;
  }
  fprintf(out, "total mass [kg] %.6g\n", total);
  int blocking = 0;
  for (int i = 0; i < m->ndiag; ++i) blocking += m->diag[i].blocks_run;
  fprintf(out, "warnings        %d (%d block a run)\n", m->ndiag, blocking);
}

#ifdef SIDCAR_HAVE_SIM
static void print_column(void *user, const char *name) {
  fprintf(user, "  %s\n", name);
}

// The inputs of the model's run (sidcar/sim.h) and, asked, the columns it
// records: both exist once the sim is built.
static void print_run_facts(FILE *out, const scModel *m, bool channels) {
  scError err = {{0}};
  if (sc_model_blocks_run(m, &err)) return;
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) {
    fprintf(out, "inputs          not listed: %s\n", err.message);
    return;
  }
  int n = 0, torques = 0;
  for (int i = 0; i < sc_sim_input_count(s); ++i) {
    const scSimInputDef *d = sc_sim_input_def(s, i);
    if (sc_sim_input_listed(d)) n++;
    else if (strncmp(d->name, "torque.", 7) == 0) torques++; // force. too
  }
  fprintf(out, "inputs          %d, and torque.<link>.x|y|z, force.<link>.x|y|z "
          "on %d links\n", n, torques / 3);
  for (int i = 0; i < sc_sim_input_count(s); ++i) {
    const scSimInputDef *d = sc_sim_input_def(s, i);
    if (!sc_sim_input_listed(d)) continue;
    fprintf(out, "  %-28s [%s] %g .. %g%s, start %g", d->name, d->unit,
            d->lo, d->hi, d->whole ? " whole" : "",
            sc_sim_input_value(s, i));
    if (d->alias) fprintf(out, " (also '%s')", d->alias);
    fputc('\n', out);
  }
  if (channels) {
    fprintf(out, "channels        %d (the columns of channels.csv)\n",
            sc_recorder_columns(s, NULL, NULL, &err));
    sc_recorder_columns(s, print_column, out, &err);
  }
  sc_sim_destroy(s);
}
#endif

int sc_cmd_check(int argc, char **argv) {
  CheckArgs a;
  memset(&a, 0, sizeof a);
  scOption options[SC_MAX_OPTIONS];
  const char *positional[1] = {NULL};
  scCommandSpec spec;
  make_spec(&a, options, sizeof options, positional, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scCliOverrides sets;
  scError err = {{0}};
  if (!sc_cli_overrides(&a.sets, &sets, &err)) {
    fprintf(stderr, "sidcar check: %s\n", err.message);
    return SC_EXIT_USAGE;
  }
  scModel *m = sc_cli_load_model_set(&spec, a.package_path, sets.ov, sets.n);
  if (!m) return SC_EXIT_USAGE;
  for (int i = 0; i < m->ndiag; ++i)
    fprintf(stderr, "warning: %s%s\n", m->diag[i].message,
            m->diag[i].blocks_run ? " [blocks a run]" : "");
  print_summary(stdout, m);
#ifdef SIDCAR_HAVE_SIM
  print_run_facts(stdout, m, a.channels);
#endif
  sc_model_free(m);
  return SC_EXIT_OK;
}
