// A sweep's Slurm job array (see sweep_slurm.h).
#include "sweep_slurm.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

// Writes s as a single-quoted sh word.
static void sh_quote(FILE *f, const char *s) {
  fputc('\'', f);
  for (; *s; ++s) {
    if (*s == '\'') fputs("'\\''", f);
    else fputc(*s, f);
  }
  fputc('\'', f);
}

// Runs argv[0] (found on PATH) with its stdout in out[0, cap) and its
// stderr in err_out[0, err_cap): the exit status, or -1 if it cannot run.
static int run_capture(char *const *argv, char *out, size_t cap,
                       char *err_out, size_t err_cap) {
  int po[2], pe[2];
  if (pipe(po) != 0) return -1;
  if (pipe(pe) != 0) {
    close(po[0]);
    close(po[1]);
    return -1;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, po[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, pe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, po[0]);
  posix_spawn_file_actions_addclose(&fa, pe[0]);
  pid_t pid;
  int rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(po[1]);
  close(pe[1]);
  if (rc != 0) {
    close(po[0]);
    close(pe[0]);
    errno = rc;
    return -1;
  }
  // sbatch and squeue say little: read stdout, then stderr.
  size_t n = 0;
  ssize_t got;
  while ((got = read(po[0], out + n, cap - 1 - n)) > 0) n += (size_t)got;
  out[n] = 0;
  char sink[256];
  while (read(po[0], sink, sizeof sink) > 0) {
  }
  n = 0;
  while ((got = read(pe[0], err_out + n, err_cap - 1 - n)) > 0)
    n += (size_t)got;
  err_out[n] = 0;
  while (read(pe[0], sink, sizeof sink) > 0) {
  }
  close(po[0]);
  close(pe[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

static void chomp(char *s) {
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' '))
    s[--n] = 0;
}

bool sweep_slurm_submit(const SweepPlan *p, const int *todo, int ntodo,
                        int chunk, char *const *sbatch_args, int nargs,
                        char *job_id, size_t cap, scError *err) {
  char slurm[PATH_MAX], sub[PATH_MAX + 32], path[PATH_MAX + 64];
  snprintf(slurm, sizeof slurm, "%s/slurm", p->dir);
  if (mkdir(slurm, 0777) != 0 && errno != EEXIST) {
    sc_error_set(err, "cannot create %s: %s", slurm, strerror(errno));
    return false;
  }
  // submit_1, submit_2, ...: a resubmission never writes over the files
  // of a job that may still run.
  for (int k = 1;; ++k) {
    snprintf(sub, sizeof sub, "%s/submit_%d", slurm, k);
    if (mkdir(sub, 0777) == 0) break;
    if (errno != EEXIST) {
      sc_error_set(err, "cannot create %s: %s", sub, strerror(errno));
      return false;
    }
  }
  char exe[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) {
    sc_error_set(err, "cannot find this program (/proc/self/exe): %s",
                 strerror(errno));
    return false;
  }
  exe[n] = 0;
  int ntask = (ntodo + chunk - 1) / chunk;
  snprintf(path, sizeof path, "%s/tasks.txt", sub);
  FILE *f = fopen(path, "w");
  if (!f) {
    sc_error_set(err, "cannot write %s: %s", path, strerror(errno));
    return false;
  }
  fprintf(f, "dir\t%s\n", p->dir);
  for (int t = 0; t < ntask; ++t) {
    fprintf(f, "task\t%d\t", t);
    for (int i = t * chunk; i < ntodo && i < (t + 1) * chunk; ++i)
      fprintf(f, "%s%d", i > t * chunk ? " " : "", todo[i]);
    fputc('\n', f);
  }
  bool ok = fclose(f) == 0;
  snprintf(path, sizeof path, "%s/job.sh", sub);
  f = ok ? fopen(path, "w") : NULL;
  if (!f) {
    sc_error_set(err, "cannot write %s: %s", path, strerror(errno));
    return false;
  }
  fputs("#!/bin/sh\n# sidcar sweep --slurm: an array task runs its chunk of "
        "points (tasks.txt) as\n# child runs of sidcar; written by sidcar "
        "sweep, submitted with sbatch --array.\n#SBATCH "
        "--job-name=sidcar-sweep\n#SBATCH --output=", f);
  fprintf(f, "%s/task_%%a.log\nexec ", sub);
  sh_quote(f, exe);
  fputs(" sweep --task \"$SLURM_ARRAY_TASK_ID\" ", f);
  sh_quote(f, sub);
  fputc('\n', f);
  ok = fclose(f) == 0 && chmod(path, 0755) == 0;
  if (!ok) {
    sc_error_set(err, "cannot write %s: %s", path, strerror(errno));
    return false;
  }
  // sbatch --parsable --array=0-N [options] job.sh
  char array[64];
  snprintf(array, sizeof array, "--array=0-%d", ntask - 1);
  char **argv = calloc((size_t)nargs + 5, sizeof *argv);
  if (!argv) {
    sc_error_set(err, "out of memory");
    return false;
  }
  int a = 0;
  argv[a++] = "sbatch";
  argv[a++] = "--parsable";
  argv[a++] = array;
  for (int i = 0; i < nargs; ++i) argv[a++] = sbatch_args[i];
  argv[a++] = path;
  char out[512], msg[1024];
  int rc = run_capture(argv, out, sizeof out, msg, sizeof msg);
  free(argv);
  chomp(out);
  chomp(msg);
  if (rc != 0 || !out[0]) {
    if (rc < 0)
      sc_error_set(err, "--slurm: cannot run sbatch (%s): is Slurm "
                   "installed (Debian packages slurm-client, slurm-wlm)?",
                   strerror(errno));
    else
      sc_error_set(err, "--slurm: sbatch failed (exit %d): %s", rc,
                   msg[0] ? msg : "no message");
    return false;
  }
  out[strcspn(out, ";")] = 0; // "ID;cluster"
  snprintf(job_id, cap, "%s", out);
  snprintf(path, sizeof path, "%s/job_id", sub);
  f = fopen(path, "w");
  if (f) {
    fprintf(f, "%s\n", job_id);
    fclose(f);
  }
  return true;
}

static int count_ended(const SweepPlan *p, const int *todo, int ntodo) {
  int n = 0;
  for (int i = 0; i < ntodo; ++i) {
    char dir[PATH_MAX], file[PATH_MAX + 16];
    sweep_point_dir(p, todo[i], dir, sizeof dir);
    snprintf(file, sizeof file, "%s/point.txt", dir);
    n += access(file, F_OK) == 0;
  }
  return n;
}

bool sweep_slurm_wait(const SweepPlan *p, const char *job_id,
                      const int *todo, int ntodo,
                      volatile const int *cancel) {
  int last = -1;
  for (;;) {
    char *argv[] = {"squeue", "-h", "-j", (char *)job_id, "-o", "%i", NULL};
    char out[8192], msg[1024];
    int rc = run_capture(argv, out, sizeof out, msg, sizeof msg);
    chomp(out);
    int ended = count_ended(p, todo, ntodo);
    if (ended != last) {
      printf("sidcar sweep: job %s: %d of %d points ended\n", job_id, ended,
             ntodo);
      fflush(stdout);
      last = ended;
    }
    // Gone from the queue (squeue names no task; once Slurm has forgotten
    // the job, squeue fails with "Invalid job id").
    if (rc != 0 || !out[0]) return true;
    for (int i = 0; i < 20; ++i) {
      if (*cancel) return false;
      struct timespec t = {0, 100000000L};
      nanosleep(&t, NULL);
    }
  }
}

static volatile sig_atomic_t task_signal;
static void on_task_signal(int sig) { task_signal = sig; }

int sweep_slurm_task(long task, const char *submit_dir) {
  // Slurm's SIGTERM (time limit, scancel) reaches the child run too: it
  // stops and writes what it has; this task then records the point and
  // starts no other.
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_task_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  char path[PATH_MAX + 32], dir[PATH_MAX] = "";
  snprintf(path, sizeof path, "%s/tasks.txt", submit_dir);
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "sidcar sweep: --task: %s: %s\n", path, strerror(errno));
    return 2;
  }
  char *line = NULL, *points = NULL;
  size_t cap = 0;
  ssize_t n;
  while ((n = getline(&line, &cap, f)) >= 0) {
    if (n > 0 && line[n - 1] == '\n') line[--n] = 0;
    if (strncmp(line, "dir\t", 4) == 0) {
      snprintf(dir, sizeof dir, "%s", line + 4);
    } else if (strncmp(line, "task\t", 5) == 0 && atol(line + 5) == task) {
      char *tab = strchr(line + 5, '\t');
      if (tab) points = strdup(tab + 1);
    }
  }
  free(line);
  fclose(f);
  SweepPlan p;
  scError err = {{0}};
  if (!points || !dir[0] || !sweep_plan_read(dir, &p, &err)) {
    fprintf(stderr, "sidcar sweep: --task %ld: %s\n", task,
            points ? err.message : "no such task in tasks.txt");
    free(points);
    return 2;
  }
  // Every point of the chunk names this task's output first: a point the
  // time limit keeps from starting is the time limit's too.
  char log[PATH_MAX + 32];
  snprintf(log, sizeof log, "%s/task_%ld.log", submit_dir, task);
  int list[4096], count = 0;
  for (char *tok = strtok(points, " "); tok && count < 4096;
       tok = strtok(NULL, " ")) {
    int i = atoi(tok);
    if (i < 0 || i >= p.npoint) continue;
    list[count++] = i;
    char pdir[PATH_MAX], file[PATH_MAX + 32];
    sweep_point_dir(&p, i, pdir, sizeof pdir);
    snprintf(path, sizeof path, "%s/points", p.dir);
    mkdir(path, 0777);
    mkdir(pdir, 0777);
    snprintf(file, sizeof file, "%s/slurm_log", pdir);
    FILE *s = fopen(file, "w");
    if (s) {
      fprintf(s, "%s\n", log);
      fclose(s);
    }
  }
  for (int k = 0; k < count && !task_signal; ++k) {
    sweep_point_run(&p, list[k]);
    char pdir[PATH_MAX];
    sweep_point_dir(&p, list[k], pdir, sizeof pdir);
    printf("sidcar sweep: task %ld: point %d ended (%s)\n", task, list[k],
           pdir);
    fflush(stdout);
  }
  free(points);
  sweep_plan_free(&p);
  return task_signal ? 128 + (int)task_signal : 0;
}
