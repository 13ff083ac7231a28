// A sweep's points as child runs (see sweep_point.h).
#include "sweep_point.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <json-c/json.h>

#include "sidcar/file_hash.h"

extern char **environ;

static const char kPlanMagic[] = "# sidcar sweep plan 1";

double sweep_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static bool push(char ***arr, int *n, const char *s) {
  char **grown = realloc(*arr, (size_t)(*n + 1) * sizeof *grown);
  if (!grown) return false;
  *arr = grown;
  if (!(grown[*n] = strdup(s))) return false;
  ++*n;
  return true;
}

bool sweep_plan_make(const SweepSpec *s, const char *dir, SweepPlan *p,
                     scError *err) {
  memset(p, 0, sizeof *p);
  char real[PATH_MAX];
  if (!realpath(dir, real)) {
    sc_error_set(err, "option --output: '%s': %s", dir, strerror(errno));
    return false;
  }
  char spec[PATH_MAX];
  if (!realpath(s->path, spec)) {
    sc_error_set(err, "%s: %s", s->path, strerror(errno));
    return false;
  }
  sc_file_hash(spec, p->spec_hash);
  bool ok = (p->dir = strdup(real)) && (p->spec = strdup(spec)) &&
            (p->model = strdup(s->model)) &&
            (!s->scenario || (p->scenario = strdup(s->scenario))) &&
            push(&p->args, &p->nargs, s->model);
  if (ok && s->scenario)
    ok = push(&p->args, &p->nargs, "--scenario") &&
         push(&p->args, &p->nargs, s->scenario);
  for (int i = 0; ok && i < s->nrun; ++i)
    ok = push(&p->args, &p->nargs, s->run[i]);
  int nset = 0;
  for (int j = 0; j < s->nparam; ++j) nset += s->param[j].nset;
  p->nset = nset;
  p->npoint = s->npoint;
  if (ok) ok = (p->set = calloc((size_t)s->npoint + 1, sizeof *p->set));
  for (int i = 0; ok && i < s->npoint; ++i) {
    ok = (p->set[i] = calloc((size_t)nset + 1, sizeof(char *))) != NULL;
    int k = 0;
    for (int j = 0; ok && j < s->nparam; ++j)
      for (int q = 0; ok && q < s->param[j].nset; ++q) {
        size_t len = strlen(s->param[j].set[q]) + strlen(s->value[i][j]) + 2;
        ok = (p->set[i][k] = malloc(len)) != NULL;
        if (ok)
          snprintf(p->set[i][k++], len, "%s=%s", s->param[j].set[q],
                   s->value[i][j]);
      }
  }
  if (!ok) {
    sweep_plan_free(p);
    sc_error_set(err, "out of memory");
  }
  return ok;
}

void sweep_plan_free(SweepPlan *p) {
  free(p->dir);
  free(p->spec);
  free(p->model);
  free(p->scenario);
  for (int i = 0; i < p->nargs; ++i) free(p->args[i]);
  free(p->args);
  for (int i = 0; p->set && i < p->npoint; ++i) {
    for (int k = 0; p->set[i] && k < p->nset; ++k) free(p->set[i][k]);
    free(p->set[i]);
  }
  free(p->set);
  memset(p, 0, sizeof *p);
}

// Writes text to path whole: a temporary file renamed into place.
static bool write_whole(const char *path, const char *text, scError *err) {
  size_t n = strlen(path) + 5;
  char *tmp = malloc(n);
  if (!tmp) {
    if (err) sc_error_set(err, "out of memory");
    return false;
  }
  snprintf(tmp, n, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  bool ok = f && fputs(text, f) >= 0;
  if (f && fclose(f) != 0) ok = false;
  if (ok && rename(tmp, path) != 0) ok = false;
  if (!ok) {
    if (err) sc_error_set(err, "cannot write %s: %s", path, strerror(errno));
    unlink(tmp);
  }
  free(tmp);
  return ok;
}

bool sweep_plan_write(const SweepPlan *p, scError *err) {
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  if (!m) {
    sc_error_set(err, "out of memory");
    return false;
  }
  // One field a line, tab-separated (no field holds a tab or line break:
  // --set refuses control characters, paths with them are refused here).
  fprintf(m, "%s\nspec\t%s\t%s\nmodel\t%s\n", kPlanMagic, p->spec,
          p->spec_hash, p->model);
  if (p->scenario) fprintf(m, "scenario\t%s\n", p->scenario);
  for (int i = 0; i < p->nargs; ++i) fprintf(m, "arg\t%s\n", p->args[i]);
  fprintf(m, "points\t%d\t%d\n", p->npoint, p->nset);
  for (int i = 0; i < p->npoint; ++i) {
    fprintf(m, "point\t%d", i);
    for (int k = 0; k < p->nset; ++k) fprintf(m, "\t%s", p->set[i][k]);
    fputc('\n', m);
  }
  fclose(m);
  if (!text) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (const char *c = p->dir; *c; ++c)
    if ((unsigned char)*c < 0x20) {
      free(text);
      sc_error_set(err, "option --output: the folder's path holds a control "
                   "character");
      return false;
    }
  char path[PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/plan.txt", p->dir);
  bool ok = write_whole(path, text, err);
  free(text);
  return ok;
}

bool sweep_plan_read(const char *dir, SweepPlan *p, scError *err) {
  memset(p, 0, sizeof *p);
  char path[PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/plan.txt", dir);
  FILE *f = fopen(path, "r");
  if (!f) {
    sc_error_set(err, "%s: cannot open: %s (not a sweep folder?)", path,
                 strerror(errno));
    return false;
  }
  char real[PATH_MAX];
  bool ok = realpath(dir, real) && (p->dir = strdup(real));
  char *line = NULL;
  size_t cap = 0;
  ssize_t n;
  int lineno = 0, next_point = 0;
  while (ok && (n = getline(&line, &cap, f)) >= 0) {
    ++lineno;
    if (n > 0 && line[n - 1] == '\n') line[--n] = 0;
    if (lineno == 1) {
      ok = strcmp(line, kPlanMagic) == 0;
      continue;
    }
    char *tab = strchr(line, '\t');
    if (!tab) {
      ok = false;
      break;
    }
    *tab = 0;
    char *rest = tab + 1;
    if (strcmp(line, "spec") == 0) {
      char *h = strchr(rest, '\t');
      ok = h && strlen(h + 1) == 16;
      if (ok) {
        *h = 0;
        snprintf(p->spec_hash, sizeof p->spec_hash, "%s", h + 1);
        ok = (p->spec = strdup(rest)) != NULL;
      }
    } else if (strcmp(line, "model") == 0) {
      ok = (p->model = strdup(rest)) != NULL;
    } else if (strcmp(line, "scenario") == 0) {
      ok = (p->scenario = strdup(rest)) != NULL;
    } else if (strcmp(line, "arg") == 0) {
      ok = push(&p->args, &p->nargs, rest);
    } else if (strcmp(line, "points") == 0) {
      ok = sscanf(rest, "%d\t%d", &p->npoint, &p->nset) == 2 &&
           p->npoint > 0 && p->nset >= 0 && !p->set &&
           (p->set = calloc((size_t)p->npoint + 1, sizeof *p->set));
    } else if (strcmp(line, "point") == 0 && p->set &&
               next_point < p->npoint) {
      char *field = strtok(rest, "\t");
      ok = field && atoi(field) == next_point &&
           (p->set[next_point] = calloc((size_t)p->nset + 1, sizeof(char *)));
      for (int k = 0; ok && k < p->nset; ++k) {
        field = strtok(NULL, "\t");
        ok = field && (p->set[next_point][k] = strdup(field));
      }
      ++next_point;
    } else {
      ok = false;
    }
  }
  free(line);
  fclose(f);
  if (ok && (!p->spec || !p->model || !p->set || next_point != p->npoint))
    ok = false;
  if (!ok) {
    sweep_plan_free(p);
    sc_error_set(err, "%s:%d: not a plan this sidcar wrote", path, lineno);
  }
  return ok;
}

void sweep_point_dir(const SweepPlan *p, int i, char *out, size_t cap) {
  int width = 4;
  for (int n = p->npoint - 1; n >= 10000; n /= 10) ++width;
  snprintf(out, cap, "%s/points/p%0*d", p->dir, width, i);
}

int sweep_point_argv(const SweepPlan *p, int i, char ***argv, char **buf) {
  int n = p->nargs + 2 * p->nset + 3;
  char **v = calloc((size_t)n + 1, sizeof *v);
  char *dir = malloc(PATH_MAX + 64);
  if (!v || !dir) {
    free(v);
    free(dir);
    *argv = NULL;
    *buf = NULL;
    return -1;
  }
  sweep_point_dir(p, i, dir, PATH_MAX + 64);
  int k = 0;
  for (int a = 0; a < p->nargs; ++a) v[k++] = p->args[a];
  for (int s = 0; s < p->nset; ++s) {
    v[k++] = "--set";
    v[k++] = p->set[i][s];
  }
  v[k++] = "--quiet";
  v[k++] = "--output";
  v[k++] = dir;
  *argv = v;
  *buf = dir;
  return k;
}

bool sweep_make_dirs(const char *path) {
  char buf[PATH_MAX];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *s = buf + 1; *s; ++s) {
    if (*s != '/') continue;
    *s = 0;
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return false;
    *s = '/';
  }
  return mkdir(buf, 0777) == 0 || errno == EEXIST;
}

static void point_file(const SweepPlan *p, int i, const char *name,
                       char *out, size_t cap) {
  char dir[PATH_MAX];
  sweep_point_dir(p, i, dir, sizeof dir);
  snprintf(out, cap, "%s/%s", dir, name);
}

// The point's settled state (issue 17): its run saves the state right
// after the settle (sidcar run --save-state); a run of the point again (it
// did not finish: failed, timeout, interrupted, or its summary lost)
// starts from it, but only when the state was made for exactly this point.
// settled.key beside it holds what it was made from (the point's arguments
// and the model's and scenario's bytes, by hash), written before the run
// that saves the state; the state file checks the model, the overrides
// and the options again itself (sidcar/sim_state.h).
static char *state_key(const SweepPlan *p, int i) {
  char **argv = NULL, *buf = NULL;
  int argc = sweep_point_argv(p, i, &argv, &buf);
  size_t len = 64;
  for (int k = 0; k < argc; ++k) len += strlen(argv[k]) + 1;
  char *key = argc >= 0 ? malloc(len) : NULL;
  if (key) {
    size_t o = 0;
    char model[17], scenario[17] = "";
    sc_file_hash(p->model, model);
    if (p->scenario) sc_file_hash(p->scenario, scenario);
    o += (size_t)snprintf(key + o, len - o, "model %s\nscenario %s\n", model,
                          scenario);
    for (int k = 0; k < argc; ++k)
      o += (size_t)snprintf(key + o, len - o, "%s\n", argv[k]);
  }
  free(argv);
  free(buf);
  return key;
}

// True if the file holds exactly `text`.
static bool file_holds(const char *path, const char *text) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return false;
  size_t n = strlen(text), k = 0;
  int ch;
  bool same = true;
  while (same && (ch = fgetc(fp)) != EOF) same = k < n && (char)ch == text[k++];
  fclose(fp);
  return same && k == n;
}

// The state option for point i's run: --initial-state when its saved state
// was made for it, else --save-state (an old state and key removed first,
// the new key written: a run that dies before its settle leaves no state).
static bool state_option(const SweepPlan *p, int i, const char **option,
                         char *state, size_t cap) {
  char key_path[PATH_MAX + 32];
  point_file(p, i, "settled.state", state, cap);
  point_file(p, i, "settled.key", key_path, sizeof key_path);
  char *key = state_key(p, i);
  if (!key) return false;
  struct stat st;
  if (stat(state, &st) == 0 && S_ISREG(st.st_mode) && file_holds(key_path, key)) {
    *option = "--initial-state";
    free(key);
    return true;
  }
  unlink(state);
  FILE *fp = fopen(key_path, "wb");
  bool ok = fp && fputs(key, fp) >= 0;
  if (fp) ok = fclose(fp) == 0 && ok;
  free(key);
  *option = "--save-state";
  return ok;
}

pid_t sweep_point_start(const SweepPlan *p, int i, scError *err) {
  char dir[PATH_MAX], file[PATH_MAX + 32];
  sweep_point_dir(p, i, dir, sizeof dir);
  if (!sweep_make_dirs(dir)) {
    sc_error_set(err, "cannot create %s: %s", dir, strerror(errno));
    return -1;
  }
  point_file(p, i, "point.txt", file, sizeof file);
  unlink(file);
  point_file(p, i, "run.log", file, sizeof file);
  // A run without a settle has no settled state to keep.
  bool settles = true;
  for (int a = 0; a < p->nargs; ++a)
    settles = settles && strcmp(p->args[a], "--no-settle") != 0;
  char state[PATH_MAX + 32];
  const char *state_opt = NULL;
  if (settles && !state_option(p, i, &state_opt, state, sizeof state)) {
    sc_error_set(err, "cannot write point %d's settled.key", i);
    return -1;
  }
  char **argv = NULL, *buf = NULL;
  int argc = sweep_point_argv(p, i, &argv, &buf);
  char **full = argc >= 0 ? calloc((size_t)argc + 5, sizeof *full) : NULL;
  if (!full) {
    free(argv);
    free(buf);
    sc_error_set(err, "out of memory");
    return -1;
  }
  // The child is this very program: a point is exactly a `sidcar run`.
  full[0] = "sidcar";
  full[1] = "run";
  memcpy(full + 2, argv, (size_t)argc * sizeof *full);
  if (state_opt) {
    full[2 + argc] = (char *)state_opt;
    full[3 + argc] = state;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, file,
                                   O_WRONLY | O_CREAT | O_TRUNC, 0666);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, STDIN_FILENO);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, "/proc/self/exe", &fa, NULL, full, environ);
  posix_spawn_file_actions_destroy(&fa);
  free(full);
  free(argv);
  free(buf);
  if (rc != 0) {
    sc_error_set(err, "cannot start point %d's sidcar run: %s", i,
                 strerror(rc));
    return -1;
  }
  return pid;
}

void sweep_point_finish(const SweepPlan *p, int i, int status, double wall_s,
                        bool timed_out) {
  char host[128] = "", text[512], file[PATH_MAX + 32];
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  for (char *c = host; *c; ++c)
    if (*c == ',' || *c == '"' || (unsigned char)*c < 0x20) *c = '_';
  if (WIFEXITED(status))
    snprintf(text, sizeof text, "exit\t%d\n", WEXITSTATUS(status));
  else
    snprintf(text, sizeof text, "signal\t%d\n",
             WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  size_t u = strlen(text);
  snprintf(text + u, sizeof text - u, "timeout\t%d\nwall_s\t%.6f\nhost\t%s\n",
           timed_out ? 1 : 0, wall_s, host);
  point_file(p, i, "point.txt", file, sizeof file);
  write_whole(file, text, NULL);
}

void sweep_point_run(const SweepPlan *p, int i) {
  scError err = {{0}};
  double t0 = sweep_now();
  pid_t pid = sweep_point_start(p, i, &err);
  if (pid < 0) {
    fprintf(stderr, "sidcar sweep: %s\n", err.message);
    sweep_point_finish(p, i, 127 << 8, 0.0, false);
    return;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  sweep_point_finish(p, i, status, sweep_now() - t0, false);
}


static const char *json_str(json_object *o, const char *key) {
  json_object *v;
  if (!o || !json_object_object_get_ex(o, key, &v) ||
      !json_object_is_type(v, json_type_string))
    return NULL;
  return json_object_get_string(v);
}

// summary.json is this plan's point i: the same arguments (model, run
// options, --set in order, folder) and the same model and scenario bytes.
static bool summary_matches(const SweepPlan *p, int i, json_object *js) {
  json_object *opts;
  if (!json_object_object_get_ex(js, "options", &opts) ||
      !json_object_is_type(opts, json_type_array))
    return false;
  char **argv = NULL, *buf = NULL;
  int argc = sweep_point_argv(p, i, &argv, &buf);
  // The recorded options less the state option and its file (where the
  // run started from is not what it computed: a run from its own saved
  // state is byte-identical to one that settled).
  int nrec = (int)json_object_array_length(opts), k = 0;
  bool ok = argc >= 0;
  for (int r = 0; ok && r < nrec; ++r) {
    json_object *e = json_object_array_get_idx(opts, (size_t)r);
    const char *v = json_object_is_type(e, json_type_string)
                        ? json_object_get_string(e) : NULL;
    if (v && (strcmp(v, "--save-state") == 0 ||
              strcmp(v, "--initial-state") == 0)) {
      ++r;
      continue;
    }
    ok = v && k < argc && strcmp(v, argv[k]) == 0;
    ++k;
  }
  ok = ok && k == argc;
  free(argv);
  free(buf);
  json_object *mf, *sf;
  char hash[17];
  if (ok) {
    sc_file_hash(p->model, hash);
    ok = json_object_object_get_ex(js, "model_file", &mf) &&
         json_str(mf, "fnv1a64") && strcmp(json_str(mf, "fnv1a64"), hash) == 0;
  }
  if (ok && p->scenario) {
    sc_file_hash(p->scenario, hash);
    ok = json_object_object_get_ex(js, "scenario_file", &sf) &&
         json_str(sf, "fnv1a64") && strcmp(json_str(sf, "fnv1a64"), hash) == 0;
  }
  return ok;
}

// Slurm's own words in the task's output when it stops a task at its
// time limit: "*** JOB 12 ON node CANCELLED AT ... DUE TO TIME LIMIT ***".
static bool slurm_says(const SweepPlan *p, int i, const char *what) {
  char file[PATH_MAX + 32], log[PATH_MAX];
  point_file(p, i, "slurm_log", file, sizeof file);
  FILE *f = fopen(file, "r");
  if (!f) return false;
  bool got = fgets(log, sizeof log, f) != NULL;
  fclose(f);
  if (!got) return false;
  log[strcspn(log, "\n")] = 0;
  f = fopen(log, "r");
  if (!f) return false;
  char line[1024];
  bool found = false;
  while (!found && fgets(line, sizeof line, f))
    found = strstr(line, what) != NULL;
  fclose(f);
  return found;
}

void sweep_point_state(const SweepPlan *p, int i, PointState *st) {
  memset(st, 0, sizeof *st);
  st->wall_s = NAN;
  snprintf(st->status, sizeof st->status, "pending");
  char file[PATH_MAX + 32];
  point_file(p, i, "summary.json", file, sizeof file);
  const char *sum = NULL;
  json_object *js = json_object_from_file(file);
  if (js && summary_matches(p, i, js)) {
    st->have_summary = true;
    sum = json_str(js, "status");
  }
  // point.txt: how the child ended, measured apart.
  point_file(p, i, "point.txt", file, sizeof file);
  FILE *f = fopen(file, "r");
  bool ended = false, timed_out = false, exited = false;
  int code = -1;
  if (f) {
    char key[32], val[200];
    while (fscanf(f, "%31[^\t]\t%199[^\n]\n", key, val) == 2) {
      if (strcmp(key, "exit") == 0) ended = exited = true, code = atoi(val);
      else if (strcmp(key, "signal") == 0) ended = true, code = atoi(val);
      else if (strcmp(key, "timeout") == 0) timed_out = atoi(val) != 0;
      else if (strcmp(key, "wall_s") == 0) st->wall_s = strtod(val, NULL);
      else if (strcmp(key, "host") == 0)
        snprintf(st->host, sizeof st->host, "%.127s", val);
    }
    fclose(f);
  }
  timed_out |= slurm_says(p, i, "DUE TO TIME LIMIT");
  const char *s = "pending";
  if (sum && (strcmp(sum, "ok") == 0 || strcmp(sum, "diverged") == 0)) {
    s = sum;
    st->done = true;
  } else if (timed_out) {
    s = "timeout";
  } else if (sum && strcmp(sum, "interrupted") == 0) {
    s = "interrupted";
  } else if (ended) {
    // 128 + SIGINT / SIGTERM: stopped before it recorded anything
    bool stopped = exited ? (code == 130 || code == 143)
                          : (code == SIGINT || code == SIGTERM);
    s = stopped ? "interrupted" : "failed";
  } else if (slurm_says(p, i, "CANCELLED")) {
    s = "interrupted";
  }
  snprintf(st->status, sizeof st->status, "%s", s);
  json_object_put(js);
}
