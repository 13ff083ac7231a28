// sidcar check: loads a URDF with its sidcar: elements, reports what is
// wrong (exit 2) or summarises the model (exit 0). Warnings go to stderr;
// those that keep a file from being simulated say so.
#include <stdio.h>
#include <string.h>

#include "cli_model.h"
#include "commands.h"
#include "options.h"
#include "sidcar/model.h"

typedef struct CheckArgs {
  const char *package_path;
} CheckArgs;

static void make_spec(CheckArgs *a, scOption *opt, size_t cap,
                      const char **positional, scCommandSpec *spec) {
  scOption table[] = {
      {"package-path", SC_OPT_STRING, &a->package_path, "",
       "$ROS_PACKAGE_PATH",
       "colon-separated directories for package://NAME/PATH meshes "
       "(DIR/NAME/PATH)", NULL, false},
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  (void)cap;
  memcpy(opt, table, sizeof table);
  spec->name = "check";
  spec->usage = "sidcar check FILE.urdf [--package-path DIRS]";
  spec->summary =
      "Loads a URDF file and its sidcar: extension elements (see\n"
      "docs/urdf-extensions.md), checks everything, and prints a summary:\n"
      "links, bodies after merging fixed joints, joints by type, degrees of\n"
      "freedom, SID elements, loops, gears, drives, and the mass of every\n"
      "body. Problems that do not make the file invalid (a missing mesh, a\n"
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

// "k 1e+05 N/m", "table of 5 points", with the stops.
static void print_params(FILE *out, const scSidParams *p, bool rotational) {
  const char *unit = rotational ? "N m/rad" : "N/m";
  if (p->curve.kind == SC_CURVE_TABLE)
    fprintf(out, "table of %zu points", p->curve.count);
  else
    fprintf(out, "k %g %s", p->curve.k, unit);
  if (p->curve.kind == SC_CURVE_LINEAR) {
    const scStop *s[2] = {&p->curve.compression, &p->curve.rebound};
    for (int i = 0; i < 2; ++i)
      if (s[i]->enabled)
        fprintf(out, ", %s stop gap %g coef %g exp %g",
                i ? "rebound" : "compression", s[i]->gap, s[i]->coef,
                s[i]->exponent);
  }
  fprintf(out, ", loss %g, omega1 %g 1/s, omega2 %g 1/s, %s stiffness",
          p->loss, p->omega1, p->omega2, sc_sid_stiffness_name(p->stiffness));
  if (p->stiffness == SC_SID_FIXED) fprintf(out, " %g %s", p->fixed_ks, unit);
  fprintf(out, ", %s scheme\n", sc_sid_scheme_name(p->scheme));
}

static const char *link_name(const scModel *m, int link) {
  return link < 0 ? "world" : m->link[link].name;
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
  fprintf(out, "sid elements    %d on joints, %d bushings (%d channels)\n",
          m->nsid, m->nbushing, 6 * m->nbushing);
  for (int i = 0; i < m->nsid; ++i) {
    const scJointSid *s = &m->sid[i];
    const scJoint *J = &m->joint[s->joint];
    fprintf(out, "  sid '%s' on %s joint '%s': ", s->name,
            joint_type(J->type), J->name);
    print_params(out, &s->params, J->type != SC_JOINT_PRISMATIC);
  }
  static const char *const axes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < m->nbushing; ++i) {
    const scBushing *b = &m->bushing[i];
    fprintf(out, "  bushing '%s' between '%s' and '%s'\n", b->name,
            link_name(m, b->link1), link_name(m, b->link2));
    for (int c = 0; c < 6; ++c) {
      fprintf(out, "    %-2s ", axes[c]);
      print_params(out, &b->channel[c], c >= 3);
    }
  }
  static const char *const loops[] = {"revolute", "spherical", "prismatic",
                                      "fixed"};
  fprintf(out, "loops           %d\n", m->nloop);
  for (int i = 0; i < m->nloop; ++i)
    fprintf(out, "  loop '%s' (%s) between '%s' and '%s'\n", m->loop[i].name,
            loops[m->loop[i].type % 4], link_name(m, m->loop[i].link1),
            link_name(m, m->loop[i].link2));
  fprintf(out, "gears           %d\n", m->ngear);
  for (int i = 0; i < m->ngear; ++i)
    fprintf(out, "  gear '%s': '%s' -> '%s', ratio %g, backlash %g rad\n",
            m->gear[i].name, m->joint[m->gear[i].joint1].name,
            m->joint[m->gear[i].joint2].name, m->gear[i].ratio,
            m->gear[i].backlash);
  fprintf(out, "drives          %d\n", m->ndrive);
  for (int i = 0; i < m->ndrive; ++i)
    fprintf(out, "  drive '%s' on joint '%s'\n", m->drive[i].name,
            m->joint[m->drive[i].joint].name);
  if (m->ntire > 0) fprintf(out, "tires           %d\n", m->ntire);
  for (int i = 0; i < m->ntire; ++i)
    fprintf(out, "  tire '%s' on joint '%s': radius %g m, kz %g N/m, mu %g\n",
            m->tire[i].name, m->joint[m->tire[i].joint].name,
            m->tire[i].params.radius, m->tire[i].params.kz,
            m->tire[i].params.mu);
  if (m->nclutch > 0) fprintf(out, "clutches        %d\n", m->nclutch);
  for (int i = 0; i < m->nclutch; ++i)
    fprintf(out, "  clutch '%s' between joints '%s' and '%s': capacity %g "
            "N m\n", m->clutch[i].name, m->joint[m->clutch[i].joint1].name,
            m->joint[m->clutch[i].joint2].name,
            m->clutch[i].surfaces * m->clutch[i].mu *
                m->clutch[i].clamp_force * m->clutch[i].radius);
  if (m->ndamper > 0) fprintf(out, "dampers         %d\n", m->ndamper);
  for (int i = 0; i < m->ndamper; ++i) {
    const scCurve *c = &m->damper[i].curve;
    bool slide = m->joint[m->damper[i].joint].type == SC_JOINT_PRISMATIC;
    if (c->kind == SC_CURVE_LINEAR)
      fprintf(out, "  damper '%s' on joint '%s': linear, c %g %s\n",
              m->damper[i].name, m->joint[m->damper[i].joint].name, c->k,
              slide ? "N s/m" : "N m s/rad");
    else
      fprintf(out, "  damper '%s' on joint '%s': curve of %zu points\n",
              m->damper[i].name, m->joint[m->damper[i].joint].name, c->count);
  }
  if (m->nshaft > 0) fprintf(out, "shafts          %d\n", m->nshaft);
  for (int i = 0; i < m->nshaft; ++i)
    fprintf(out, "  shaft '%s' from link '%s' to link '%s'\n",
            m->shaft[i].name,
            m->shaft[i].link1 < 0 ? "world" : m->link[m->shaft[i].link1].name,
            m->link[m->shaft[i].link2].name);
  if (m->nbrake > 0) fprintf(out, "brakes          %d\n", m->nbrake);
  for (int i = 0; i < m->nbrake; ++i)
    fprintf(out, "  brake '%s' on joint '%s': up to %g N m\n",
            m->brake[i].name, m->joint[m->brake[i].joint].name,
            m->brake[i].torque_max);
  if (m->ncrank_torque > 0)
    fprintf(out, "crank torques   %d\n", m->ncrank_torque);
  for (int i = 0; i < m->ncrank_torque; ++i)
    fprintf(out, "  crank_torque '%s' on joint '%s': inline 4, gas order 2 "
            "%g x mean, reciprocating %g kg at %g m\n",
            m->crank_torque[i].name, m->joint[m->crank_torque[i].joint].name,
            m->crank_torque[i].gas_order2, m->crank_torque[i].osc_mass,
            m->crank_torque[i].crank_radius);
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

int sc_cmd_check(int argc, char **argv) {
  CheckArgs a = {NULL};
  scOption options[SC_MAX_OPTIONS];
  const char *positional[1] = {NULL};
  scCommandSpec spec;
  make_spec(&a, options, sizeof options, positional, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scModel *m = sc_cli_load_model(&spec, a.package_path);
  if (!m) return SC_EXIT_USAGE;
  for (int i = 0; i < m->ndiag; ++i)
    fprintf(stderr, "warning: %s%s\n", m->diag[i].message,
            m->diag[i].blocks_run ? " [blocks a run]" : "");
  print_summary(stdout, m);
  sc_model_free(m);
  return SC_EXIT_OK;
}
