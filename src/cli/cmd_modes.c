// sidcar modes: the rigid-body modes of a model about its static
// equilibrium (src/modes/modes.h, docs/modes.md): a table on stdout,
// DIR/modes.json, and with --frames an animation of each mode shape.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_model.h"
#include "commands.h"
#include "modes.h"
#include "modes_frames.h"
#include "options.h"
#include "overrides.h"
#include "sidcar/format_g9.h"
#include "sidcar/output_file.h"

typedef struct ModesArgs {
  const char *package_path, *body, *lock, *crank_axis, *output, *frames;
  const char *size, *scenario;
  double dt, firing_hz, amplitude, frame_cycles, max_hz;
  long frames_per_cycle;
  bool no_lock_crank, isolate, free_ok;
  scOptList sets; // --set NAME=VALUE
} ModesArgs;

static void make_spec(ModesArgs *a, scOption *opt, const char **positional,
                      scCommandSpec *spec) {
  scOption table[] = {
      SC_OPT_STR_AS("body", "LINK", &a->body, "the heaviest moving body",
                    "the body whose motion the table, the decoupling and the "
                    "torque roll axis describe (any link of it)"),
      SC_OPT_STR_AS("lock", "JOINT[,JOINT]", &a->lock, "none",
                    "hinges or sliders held at their static position (a free "
                    "rotor, a mechanism that is not a mode)"),
      {"no-lock-crank", SC_OPT_FLAG, &a->no_lock_crank, "", "off",
       "leave each sidcar:engine's crank free (it is locked to the block: "
       "the engine at rest, its rotating parts move with the block)", NULL,
       false, NULL},
      {"isolate", SC_OPT_FLAG, &a->isolate, "", "off",
       "hold every body outside the body's group (joined to it by joints) "
       "at rest: the powertrain on its mounts in a vehicle", NULL, false,
       NULL},
      {"set", SC_OPT_LIST, &a->sets, "", "none", sc_cli_set_help, NULL,
       false, "NAME=VALUE"},
      {"free-ok", SC_OPT_FLAG, &a->free_ok, "", "off",
       "count motions of zero frequency (a vehicle free on the road, a "
       "tire's or a shaft's reference) instead of refusing them as a free "
       "mechanism", NULL, false, NULL},
      SC_OPT_NUM("max-hz", &a->max_hz, "Hz", "all",
                 "report only the modes up to this undamped frequency (each "
                 "costs an eigen-solution an iteration)"),
      SC_OPT_STR_AS("crank-axis", "X,Y,Z", &a->crank_axis,
                    "the engine's crank axis",
                    "crank axis in the body's frame, for the torque roll "
                    "axis"),
      SC_OPT_NUM("firing-hz", &a->firing_hz, "Hz", "the engine's idle",
                 "idle firing frequency the modes are compared with"),
      {"scenario", SC_OPT_STRING, &a->scenario, "", "none",
       "a scenario whose inputs at t = 0 hold in the settle and the "
       "linearisation (brakes on, a gear: docs/scenarios.md)", NULL, false,
       NULL},
      SC_OPT_NUM("dt", &a->dt, "s", "1e-4",
                 "time step of the linearised step (as the run's)"),
      SC_OPT_STR_AS("output", "DIR", &a->output, "out/modes",
                    "where modes.json is written"),
      SC_OPT_STR_AS("frames", "DIR", &a->frames, "none",
                    "animate each mode shape: DIR/mode_N/frame_000000.png ..."),
      SC_OPT_NUM("amplitude", &a->amplitude, "m", "0.05",
                 "largest displacement of a shape's point in the frames"),
      SC_OPT_NUM("frame-cycles", &a->frame_cycles, "", "1",
                 "cycles of each mode in its frames"),
      {"frames-per-cycle", SC_OPT_COUNT, &a->frames_per_cycle, "", "24",
       "frames a cycle", NULL, false, NULL},
      SC_OPT_STR_AS("size", "WxH", &a->size, "960x540", "frame size [px]"),
      {"package-path", SC_OPT_STRING, &a->package_path, "",
       "$ROS_PACKAGE_PATH",
       "colon-separated directories for package://NAME/PATH meshes", NULL,
       false, "DIRS"},
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  memcpy(opt, table, sizeof table);
  spec->name = "modes";
  spec->usage = "sidcar modes FILE.urdf [--body LINK] [--output DIR] "
                "[--frames DIR] [options]";
  spec->summary =
      "Settles the model as a run does, linearises the simulator's step\n"
      "about that static equilibrium (finite differences: constraints,\n"
      "gravity, preloads and every element included) and solves the\n"
      "eigenproblem (LAPACK). Each SID channel acts as its complex\n"
      "stiffness k_s (1 + j tg phi) at the mode's own frequency, iterated\n"
      "to consistency. For each mode: undamped and damped frequency,\n"
      "damping ratio, shape, and the kinetic energy shares of the body\n"
      "(decoupling); the body's torque roll axis and the mounts' elastic\n"
      "centre. docs/modes.md.\n"
      "Exit status: 0 done, 1 no equilibrium or the step failed, 2 bad\n"
      "input (no such link, a free mechanism, usage).";
  spec->options = opt;
  spec->positional = positional;
  spec->max_positional = 1;
}

// Creates dir (one level); fine if it exists.
static bool make_dir(const char *dir, const char *option, scError *err) {
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return true;
    sc_error_set(err, "option --%s: '%s' exists and is not a directory",
                 option, dir);
    return false;
  }
  if (mkdir(dir, 0777) != 0) {
    sc_error_set(err, "option --%s: cannot create directory '%s': %s",
                 option, dir, strerror(errno));
    return false;
  }
  return true;
}

// The heaviest moving body (not the world, not a drive's child).
static int heaviest_body(const scModel *m) {
  int best = -1;
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body[b].is_world) continue;
    if (best < 0 || m->body[b].mass > m->body[best].mass) best = b;
  }
  return best;
}

static bool parse_locks(const scModel *m, const char *text,
                        scModesOptions *o, scError *err) {
  char buf[1024];
  if (strlen(text) >= sizeof buf) {
    sc_error_set(err, "option --lock: list too long");
    return false;
  }
  strcpy(buf, text);
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
       tok = strtok_r(NULL, ",", &save)) {
    int j = sc_model_joint_index(m, tok);
    if (j < 0) {
      sc_error_set(err, "option --lock: the model has no joint '%s'", tok);
      return false;
    }
    if (o->nlock == SC_MODES_MAX_LOCK) {
      sc_error_set(err, "option --lock: more than %d joints",
                   SC_MODES_MAX_LOCK);
      return false;
    }
    o->lock[o->nlock++] = j;
  }
  return true;
}

static const char *const kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};

static void print_table(FILE *out, const scModel *m, const scModesOptions *o,
                        const scModesResult *r) {
  fprintf(out, "modes of %s about its static equilibrium (settled in %.3g "
               "s); body '%s' with %d bod%s moving with it: %.6g kg\n",
          m->name, r->settle_s, m->link[m->body[o->body].root_link].name,
          r->ngroup, r->ngroup == 1 ? "y" : "ies", r->mass);
  fprintf(out, "kinetic energy shares [%%] in the body's axes at the "
               "centre of mass\n");
  fprintf(out, "%4s %10s %10s %8s |", "mode", "f0 [Hz]", "fd [Hz]", "zeta");
  for (int i = 0; i < 6; ++i) fprintf(out, " %5s", kAxes[i]);
  if (r->firing_hz > 0.0) fprintf(out, " | fire-f0 [Hz] fire/f0");
  fputc('\n', out);
  for (int k = 0; k < r->nmode; ++k) {
    const scMode *md = &r->mode[k];
    fprintf(out, "%4d %10.4f %10.4f %8.5f |", k + 1, md->f_undamped,
            md->f_damped, md->zeta);
    for (int i = 0; i < 6; ++i) fprintf(out, " %5.1f", 100.0 * md->ked[i]);
    if (r->firing_hz > 0.0)
      fprintf(out, " | %12.3f %7.3f", r->firing_hz - md->f_undamped,
              r->firing_hz / md->f_undamped);
    fputc('\n', out);
  }
  if (r->zero > 0)
    fprintf(out, "%d motion%s of zero frequency (--free-ok)\n", r->zero,
            r->zero == 1 ? "" : "s");
  if (r->above > 0)
    fprintf(out, "%d mode%s above --max-hz %.4g Hz not listed\n", r->above,
            r->above == 1 ? "" : "s", o->max_hz);
  if (r->firing_hz > 0.0)
    fprintf(out, "idle firing %.4g Hz\n", r->firing_hz);
  if (r->has_tra)
    fprintf(out, "torque roll axis (world) %.5f %.5f %.5f, %.4f deg from "
                 "the crank axis %.5f %.5f %.5f\n",
            r->tra[0], r->tra[1], r->tra[2], r->tra_angle_deg,
            r->crank_axis[0], r->crank_axis[1], r->crank_axis[2]);
  if (r->has_elastic)
    fprintf(out, "elastic centre (world) %.4f %.4f %.4f m, %.4f m from the "
                 "torque roll axis; elastic roll axis %.5f %.5f %.5f, %.3f "
                 "deg from it\n",
            r->elastic_centre[0], r->elastic_centre[1], r->elastic_centre[2],
            r->elastic_tra_distance, r->elastic_axis[0], r->elastic_axis[1],
            r->elastic_axis[2], r->elastic_tra_angle_deg);
}

// JSON has no NaN/Inf: null.
static void put_g9(FILE *f, double v) {
  char buf[SC_G9_MAX];
  if (!isfinite(v)) {
    fputs("null", f);
    return;
  }
  sc_format_g9(v, buf);
  fputs(buf, f);
}

// A JSON string: quotes, backslashes and control characters escaped.
static void put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; ++s) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') fprintf(f, "\\%c", ch);
    else if (ch < 0x20) fprintf(f, "\\u%04x", ch);
    else fputc(ch, f);
  }
  fputc('"', f);
}

static void put_vec(FILE *f, const double *v, int n) {
  fputc('[', f);
  for (int i = 0; i < n; ++i) {
    if (i) fputs(", ", f);
    put_g9(f, v[i]);
  }
  fputc(']', f);
}

static void write_json(FILE *f, const scModel *m, const scModesOptions *o,
                       const scModesResult *r) {
  fputs("{\n  \"model\": ", f);
  put_string(f, m->name);
  fputs(",\n  \"body\": ", f);
  put_string(f, m->link[m->body[o->body].root_link].name);
  fputs(",\n  \"dt\": ", f);
  put_g9(f, o->sim.dt);
  fputs(",\n  \"mass\": ", f);
  put_g9(f, r->mass);
  fputs(",\n  \"com\": ", f);
  put_vec(f, r->com, 3);
  fputs(",\n  \"inertia\": ", f);
  put_vec(f, r->inertia, 9);
  fputs(",\n  \"body_rotation\": ", f);
  put_vec(f, r->body_rot, 9);
  fprintf(f, ",\n  \"group_bodies\": %d,\n  \"eigenvalues\": {\"physical\": "
             "%d, \"constraint\": %d, \"zero\": %d, \"above_max_hz\": "
             "%d},\n",
          r->ngroup, r->physical, r->constraint, r->zero, r->above);
  fputs("  \"firing_hz\": ", f);
  put_g9(f, r->firing_hz);
  fputs(",\n  \"torque_roll_axis\": ", f);
  if (r->has_tra) {
    fputs("{\"axis\": ", f);
    put_vec(f, r->tra, 3);
    fputs(", \"crank_axis\": ", f);
    put_vec(f, r->crank_axis, 3);
    fputs(", \"angle_deg\": ", f);
    put_g9(f, r->tra_angle_deg);
    fputs("}", f);
  } else {
    fputs("null", f);
  }
  fputs(",\n  \"elastic_centre\": ", f);
  if (r->has_elastic) {
    fputs("{\"point\": ", f);
    put_vec(f, r->elastic_centre, 3);
    fputs(", \"roll_axis\": ", f);
    put_vec(f, r->elastic_axis, 3);
    fputs(", \"angle_to_tra_deg\": ", f);
    put_g9(f, r->elastic_tra_angle_deg);
    fputs(", \"distance_to_tra\": ", f);
    put_g9(f, r->elastic_tra_distance);
    fputs("}", f);
  } else {
    fputs("null", f);
  }
  fputs(",\n  \"modes\": [\n", f);
  for (int k = 0; k < r->nmode; ++k) {
    const scMode *md = &r->mode[k];
    fprintf(f, "    {\"mode\": %d, \"f_undamped_hz\": ", k + 1);
    put_g9(f, md->f_undamped);
    fputs(", \"f_damped_hz\": ", f);
    put_g9(f, md->f_damped);
    fputs(", \"zeta\": ", f);
    put_g9(f, md->zeta);
    fprintf(f, ", \"iterations\": %d,\n     \"shape\": ", md->iterations);
    put_vec(f, md->shape, 6);
    fputs(",\n     \"ked\": ", f);
    put_vec(f, md->ked, 6);
    if (r->firing_hz > 0.0) {
      fputs(", \"firing_minus_f_hz\": ", f);
      put_g9(f, r->firing_hz - md->f_undamped);
    }
    fputs(",\n     \"bodies\": {", f);
    for (int b = 0; b < r->nmoving; ++b) {
      if (b) fputs(", ", f);
      put_string(f, m->link[m->body[r->moving_body[b]].root_link].name);
      fputs(": ", f);
      put_vec(f, md->body_shape + 6 * b, 6);
    }
    fprintf(f, "}}%s\n", k + 1 < r->nmode ? "," : "");
  }
  fputs("  ]\n}\n", f);
}

int sc_cmd_modes(int argc, char **argv) {
  ModesArgs a = {.dt = 1e-4, .amplitude = 0.05, .frame_cycles = 1.0,
                 .frames_per_cycle = 24, .size = "960x540"};
  scOption options[SC_MAX_OPTIONS];
  const char *positional[1] = {NULL};
  scCommandSpec spec;
  make_spec(&a, options, positional, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scError err = {{0}};
  int rc = SC_EXIT_USAGE, w = 0, h = 0;
  scModesOptions o = sc_modes_default_options();
  scModesResult r;
  memset(&r, 0, sizeof r);
  if (!(a.dt > 0.0)) {
    fprintf(stderr, "sidcar modes: option --dt must be > 0 (got %g)\n", a.dt);
    return SC_EXIT_USAGE;
  }
  if (sc_options_given(&spec, "max-hz") && !(a.max_hz > 0.0)) {
    fprintf(stderr, "sidcar modes: option --max-hz must be > 0 (got %g)\n",
            a.max_hz);
    return SC_EXIT_USAGE;
  }
  if (sc_options_given(&spec, "firing-hz") && !(a.firing_hz > 0.0)) {
    fprintf(stderr, "sidcar modes: option --firing-hz must be > 0 (got %g)\n",
            a.firing_hz);
    return SC_EXIT_USAGE;
  }
  if (!(a.amplitude > 0.0) || !(a.frame_cycles > 0.0) ||
      a.frames_per_cycle < 2) {
    fprintf(stderr, "sidcar modes: options --amplitude and --frame-cycles "
                    "must be > 0, --frames-per-cycle >= 2\n");
    return SC_EXIT_USAGE;
  }
  if (!sc_parse_size(a.size, &w, &h, &err)) {
    fprintf(stderr, "sidcar modes: %s\n", err.message);
    return SC_EXIT_USAGE;
  }
  scCliOverrides sets;
  if (!sc_cli_overrides(&a.sets, &sets, &err)) {
    fprintf(stderr, "sidcar modes: %s\n", err.message);
    return SC_EXIT_USAGE;
  }
  scModel *m = sc_cli_load_model_set(&spec, a.package_path, sets.ov, sets.n);
  if (!m) return SC_EXIT_USAGE;
  scScenario *scen = NULL;
  if (a.scenario && !(scen = sc_scenario_load(a.scenario, &err))) goto done;
  o.scenario = scen;
  o.sim.dt = a.dt;
  o.firing_hz = a.firing_hz;
  o.lock_cranks = !a.no_lock_crank;
  o.isolate = a.isolate;
  o.free_ok = a.free_ok;
  if (sc_options_given(&spec, "max-hz")) o.max_hz = a.max_hz;
  if (a.body) {
    int link = sc_model_link_index(m, a.body);
    if (link < 0) {
      sc_error_set(&err, "option --body: the model has no link '%s'", a.body);
      goto done;
    }
    o.body = m->link[link].body;
  } else if ((o.body = heaviest_body(m)) < 0) {
    sc_error_set(&err, "the model has no moving body");
    goto done;
  }
  if (a.lock && !parse_locks(m, a.lock, &o, &err)) goto done;
  if (a.crank_axis) {
    if (!sc_parse_vec3(a.crank_axis, "crank-axis", o.crank_axis, &err))
      goto done;
    double n = sqrt(o.crank_axis[0] * o.crank_axis[0] +
                    o.crank_axis[1] * o.crank_axis[1] +
                    o.crank_axis[2] * o.crank_axis[2]);
    if (!(n > 0.0)) {
      sc_error_set(&err, "option --crank-axis: the axis must not be 0");
      goto done;
    }
    o.crank_axis_given = true;
  }
  const char *dir = a.output ? a.output : "out/modes";
  if (!a.output && !make_dir("out", "output", &err)) goto done;
  if (!make_dir(dir, "output", &err)) goto done;
  char json[4200];
  snprintf(json, sizeof json, "%s/modes.json", dir);
  if (!sc_output_check(json, "output", &err)) goto done;
  if (a.frames && !make_dir(a.frames, "frames", &err)) goto done;
  rc = sc_modes_compute(m, &o, &r, &err);
  if (rc != 0) goto done;
  print_table(stdout, m, &o, &r);
  scOutputFile f;
  rc = SC_EXIT_FAILED;
  if (!sc_output_open(&f, json, "output", &err)) goto done;
  write_json(f.fp, m, &o, &r);
  if (!sc_output_commit(&f, &err)) goto done;
  if (a.frames) {
    scModesFramesDef fd = {a.frames, w, h, a.amplitude, a.frame_cycles,
                           (int)a.frames_per_cycle};
    if (!sc_modes_frames_write(&fd, m, &o.sim, &r, &err)) goto done;
  }
  rc = SC_EXIT_OK;
done:
  if (rc != SC_EXIT_OK) fprintf(stderr, "sidcar modes: %s\n", err.message);
  sc_modes_result_free(&r);
  sc_scenario_free(scen);
  sc_model_free(m);
  return rc;
}
