// sidcar sweep: a design of experiments over a model's parameters, each
// point a `sidcar run` (a child process of this program), run here with
// --jobs N or on a Slurm cluster as a job array; one merged table, the
// sensitivities and plots (docs/sweep.md).
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "commands.h"
#include "options.h"
#include "sweep_point.h"
#include "sidcar/file_hash.h"
#include "sweep_slurm.h"
#include "sweep_spec.h"
#include "sweep_table.h"

typedef struct SweepArgs {
  const char *output, *collect;
  long jobs, chunk, task;
  double timeout;
  bool slurm, no_wait;
  scOptList sbatch;
} SweepArgs;

static void make_spec(SweepArgs *a, scOption *opt, scCommandSpec *spec,
                      const char **positional) {
  scOption table[] = {
      SC_OPT_STR_AS("output", "DIR", &a->output, "out/<spec name>",
                    "the sweep's folder: points/pNNNN/ (each a sidcar run's "
                    "output), sweep.csv, sweep.h5, sensitivities.csv, plots/ "
                    "(created)"),
      {"jobs", SC_OPT_COUNT, &a->jobs, "", "1",
       "points run at once on this machine", NULL, false, NULL},
      SC_OPT_NUM("timeout", &a->timeout, "s", "none",
                 "a point still running after this is stopped (SIGTERM), "
                 "status timeout (here; on Slurm its --time)"),
      {"slurm", SC_OPT_FLAG, &a->slurm, "", "off",
       "submit the points to Slurm as a job array (sbatch --array) and wait "
       "for it", NULL, false, NULL},
      {"no-wait", SC_OPT_FLAG, &a->no_wait, "", "off",
       "with --slurm: return once submitted; --collect DIR merges later",
       NULL, false, NULL},
      {"sbatch-arg", SC_OPT_LIST, &a->sbatch, "", "the spec's slurm: sbatch",
       "an option for sbatch, repeatable: --sbatch-arg=--partition=short "
       "--sbatch-arg=--time=00:10:00 (after the spec's)", NULL, false,
       "OPT"},
      {"chunk", SC_OPT_COUNT, &a->chunk, "", "the spec's slurm: chunk, else 1",
       "points per array task with --slurm", NULL, false, NULL},
      SC_OPT_STR_AS("collect", "DIR", &a->collect, "none",
                    "merge what the points of the sweep in DIR have so far "
                    "(no SPEC, nothing run)"),
      {"task", SC_OPT_COUNT, &a->task, "", "none",
       "internal: run array task N of the job in SUBMIT_DIR (the job's "
       "script does)", NULL, false, "N"},
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  memcpy(opt, table, sizeof table);
  spec->name = "sweep";
  spec->usage = "sidcar sweep SPEC.yaml [options] | sidcar sweep --collect "
                "DIR";
  spec->summary =
      "Runs the points of the design in SPEC.yaml (model, scenario, run\n"
      "options, parameters set with --set, full factorial or Latin\n"
      "hypercube, metrics; docs/sweep.md), each a `sidcar run` of this\n"
      "program into DIR/points/pNNNN/, here (--jobs) or as a Slurm job\n"
      "array (--slurm). A point already done (its summary.json from the\n"
      "same model, options and values) is not run again; a point that\n"
      "fails is a row with its status (ok, diverged, failed, timeout,\n"
      "interrupted, pending). DIR/sweep.csv: point, parameters, status,\n"
      "metrics, then the measured wall_s and host (sweep.h5: the same in\n"
      "HDF5); sensitivities.csv: d ln\n"
      "metric / d ln parameter by least squares; plots/METRIC.png. Exit 0\n"
      "when every point is ok, 1 when one is not, 2 on bad input.";
  spec->options = opt;
  spec->positional = positional;
  spec->max_positional = 1;
}

static int usage(const char *msg) {
  fprintf(stderr, "sidcar sweep: %s\n", msg);
  return SC_EXIT_USAGE;
}

static volatile sig_atomic_t cancel_signal;
static void on_signal(int sig) { cancel_signal = sig; }

static void remove_point_file(const SweepPlan *p, int i, const char *name) {
  char dir[PATH_MAX], file[PATH_MAX + 32];
  sweep_point_dir(p, i, dir, sizeof dir);
  snprintf(file, sizeof file, "%s/%s", dir, name);
  unlink(file);
}

typedef struct Running {
  pid_t pid;
  int point;
  double t0;
  bool term_sent, kill_sent;
} Running;

// The points todo[0..n) here, `jobs` at a time.
static void run_local(const SweepPlan *p, const int *todo, int n, int jobs,
                      double timeout) {
  Running *run = calloc((size_t)jobs, sizeof *run);
  if (!run) return;
  int next = 0, active = 0;
  bool forwarded = false;
  while ((next < n && !cancel_signal) || active > 0) {
    while (!cancel_signal && active < jobs && next < n) {
      scError err = {{0}};
      int i = todo[next++];
      remove_point_file(p, i, "slurm_log");
      double t0 = sweep_now();
      pid_t pid = sweep_point_start(p, i, &err);
      if (pid < 0) {
        fprintf(stderr, "sidcar sweep: %s\n", err.message);
        sweep_point_finish(p, i, 127 << 8, 0.0, false);
        continue;
      }
      for (int k = 0; k < jobs; ++k)
        if (!run[k].pid) {
          run[k] = (Running){pid, i, t0, false, false};
          break;
        }
      ++active;
    }
    // A SIGTERM sent to this process alone reaches the runs too (a ^C
    // reaches the whole process group by itself).
    if (cancel_signal && !forwarded) {
      for (int k = 0; k < jobs; ++k)
        if (run[k].pid) kill(run[k].pid, (int)cancel_signal);
      forwarded = true;
    }
    int status = 0;
    pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (int k = 0; k < jobs; ++k) {
        if (run[k].pid != pid) continue;
        double wall = sweep_now() - run[k].t0;
        sweep_point_finish(p, run[k].point, status, wall, run[k].term_sent);
        PointState st;
        sweep_point_state(p, run[k].point, &st);
        printf("sidcar sweep: point %d %s (%.3g s)\n", run[k].point,
               st.status, wall);
        fflush(stdout);
        run[k].pid = 0;
        --active;
      }
      continue;
    }
    double now = sweep_now();
    for (int k = 0; k < jobs && timeout > 0.0; ++k) {
      if (!run[k].pid) continue;
      if (!run[k].term_sent && now - run[k].t0 > timeout) {
        kill(run[k].pid, SIGTERM);
        run[k].term_sent = true;
      } else if (run[k].term_sent && !run[k].kill_sent &&
                 now - run[k].t0 > timeout + 10.0) {
        kill(run[k].pid, SIGKILL); // it did not stop within 10 s
        run[k].kill_sent = true;
      }
    }
    struct timespec t = {0, 20000000L}; // 20 ms
    nanosleep(&t, NULL);
  }
  free(run);
}

// The spec of a sweep folder, as planned: the same file, unchanged.
static int load_planned(const char *dir, SweepPlan *p, SweepSpec *s) {
  scError err = {{0}};
  if (!sweep_plan_read(dir, p, &err)) return usage(err.message);
  char hash[17];
  sc_file_hash(p->spec, hash);
  if (strcmp(hash, p->spec_hash) != 0) {
    fprintf(stderr, "sidcar sweep: --collect: %s changed since the sweep in "
            "%s was planned (run sidcar sweep on it again)\n", p->spec, dir);
    sweep_plan_free(p);
    return SC_EXIT_USAGE;
  }
  if (!sweep_spec_load(p->spec, s, &err)) {
    sweep_plan_free(p);
    return usage(err.message);
  }
  return -1;
}

static int report(const SweepSpec *s, const SweepPlan *p) {
  scError err = {{0}};
  int counts[6];
  if (!sweep_table_write(s, p, true, stdout, counts, &err)) {
    fprintf(stderr, "sidcar sweep: %s\n", err.message);
    return SC_EXIT_FAILED;
  }
  printf("sidcar sweep: %d points:", s->npoint);
  for (int k = 0; k < 6; ++k)
    if (counts[k]) printf(" %d %s", counts[k], sweep_status_names[k]);
  printf("\n  %s/sweep.csv\n  %s/sweep.h5\n  %s/sensitivities.csv\n"
         "  %s/plots/\n", p->dir, p->dir, p->dir, p->dir);
  return counts[0] == s->npoint ? SC_EXIT_OK : SC_EXIT_FAILED;
}

int sc_cmd_sweep(int argc, char **argv) {
  SweepArgs a;
  memset(&a, 0, sizeof a);
  a.jobs = 1;
  scOption options[SC_MAX_OPTIONS];
  scCommandSpec spec;
  const char *positional[1] = {NULL};
  make_spec(&a, options, &spec, positional);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  bool given_task = sc_options_given(&spec, "task");
  if (given_task) {
    if (spec.positional_count != 1)
      return usage("--task N needs the job's folder (DIR/slurm/submit_K)");
    return sweep_slurm_task(a.task, positional[0]);
  }
  if (a.jobs < 1 || a.jobs > 1024)
    return usage("option --jobs must be from 1 to 1024");
  if (sc_options_given(&spec, "timeout") && !(a.timeout > 0.0))
    return usage("option --timeout must be > 0");
  if (a.no_wait && !a.slurm) return usage("option --no-wait needs --slurm");
  if ((a.sbatch.n > 0 || sc_options_given(&spec, "chunk")) && !a.slurm)
    return usage("options --sbatch-arg and --chunk need --slurm");
  if (sc_options_given(&spec, "chunk") && a.chunk < 1)
    return usage("option --chunk must be >= 1");
  if (a.slurm && sc_options_given(&spec, "timeout"))
    return usage("option --timeout is for points run here; on Slurm give "
                 "--sbatch-arg=--time=...");
  for (int i = 0; i < a.sbatch.n; ++i)
    if (a.sbatch.v[i][0] != '-')
      return usage("option --sbatch-arg: an sbatch option starts with '-' "
                   "(--sbatch-arg=--time=00:05:00)");
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  SweepSpec s;
  SweepPlan p;
  if (a.collect) {
    if (spec.positional_count != 0 || a.slurm || a.output)
      return usage("--collect DIR takes no SPEC, --slurm or --output");
    int rc = load_planned(a.collect, &p, &s);
    if (rc >= 0) return rc;
    rc = report(&s, &p);
    sweep_spec_free(&s);
    sweep_plan_free(&p);
    // What has finished is merged: pending points are no failure here.
    return rc == SC_EXIT_FAILED ? SC_EXIT_OK : rc;
  }
  if (spec.positional_count != 1)
    return usage("give one SPEC.yaml (see sidcar sweep --help)");
  scError err = {{0}};
  if (!sweep_spec_load(positional[0], &s, &err)) return usage(err.message);
  char dir[PATH_MAX];
  if (a.output) {
    snprintf(dir, sizeof dir, "%s", a.output);
  } else {
    const char *base = strrchr(s.path, '/');
    base = base ? base + 1 : s.path;
    size_t n = strcspn(base, ".");
    snprintf(dir, sizeof dir, "out/%.*s", (int)n, base);
  }
  if (!sweep_make_dirs(dir)) {
    fprintf(stderr, "sidcar sweep: option --output: cannot create '%s': "
            "%s\n", dir, strerror(errno));
    sweep_spec_free(&s);
    return SC_EXIT_USAGE;
  }
  if (!sweep_plan_make(&s, dir, &p, &err) || !sweep_plan_write(&p, &err)) {
    fprintf(stderr, "sidcar sweep: %s\n", err.message);
    sweep_spec_free(&s);
    return SC_EXIT_USAGE;
  }
  // Resume: the points whose summary is this plan's ok or diverged run
  // are done.
  int *todo = calloc((size_t)s.npoint + 1, sizeof *todo), ntodo = 0;
  if (!todo) {
    sweep_spec_free(&s);
    sweep_plan_free(&p);
    return usage("out of memory");
  }
  for (int i = 0; i < s.npoint; ++i) {
    PointState st;
    sweep_point_state(&p, i, &st);
    if (!st.done) todo[ntodo++] = i;
  }
  printf("sidcar sweep: %s: %d points, %d done before, %d to run%s\n",
         s.path, s.npoint, s.npoint - ntodo, ntodo,
         a.slurm ? " on Slurm" : "");
  fflush(stdout);
  int rc = SC_EXIT_OK;
  if (ntodo > 0 && a.slurm) {
    int chunk = sc_options_given(&spec, "chunk") ? (int)a.chunk : s.chunk;
    int nargs = s.nsbatch + a.sbatch.n;
    char **args = calloc((size_t)nargs + 1, sizeof *args);
    for (int i = 0; args && i < s.nsbatch; ++i) args[i] = s.sbatch[i];
    for (int i = 0; args && i < a.sbatch.n; ++i)
      args[s.nsbatch + i] = (char *)a.sbatch.v[i];
    for (int i = 0; i < ntodo; ++i) {
      remove_point_file(&p, todo[i], "slurm_log");
      remove_point_file(&p, todo[i], "point.txt");
    }
    char job[128];
    if (!args || !sweep_slurm_submit(&p, todo, ntodo, chunk, args, nargs,
                                     job, sizeof job, &err)) {
      fprintf(stderr, "sidcar sweep: %s\n", args ? err.message
                                                 : "out of memory");
      rc = SC_EXIT_USAGE;
    } else {
      printf("sidcar sweep: submitted job %s: %d tasks of up to %d points\n",
             job, (ntodo + chunk - 1) / chunk, chunk);
      fflush(stdout);
      if (a.no_wait) {
        printf("sidcar sweep: not waiting; sidcar sweep --collect %s merges "
               "what has finished\n", p.dir);
        rc = -1;
      } else if (!sweep_slurm_wait(&p, job, todo, ntodo, &cancel_signal)) {
        fprintf(stderr, "sidcar sweep: stopped waiting (%s); job %s goes on: "
                "sidcar sweep --collect %s merges what has finished\n",
                cancel_signal == SIGINT ? "SIGINT" : "SIGTERM", job, p.dir);
        rc = 128 + (int)cancel_signal;
      }
    }
    free(args);
  } else if (ntodo > 0) {
    run_local(&p, todo, ntodo, (int)a.jobs, a.timeout);
    if (cancel_signal) rc = 128 + (int)cancel_signal;
  }
  if (rc == SC_EXIT_OK || rc > 128) {
    int table = report(&s, &p);
    if (rc == SC_EXIT_OK) rc = table;
  } else if (rc == -1) {
    rc = SC_EXIT_OK;
  }
  free(todo);
  sweep_spec_free(&s);
  sweep_plan_free(&p);
  return rc;
}
