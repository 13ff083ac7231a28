// The CLI's job spawned and timed (cli_job.h).
#include "cli_job.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Removes dir and what it holds (files and folders of files, as a run
// writes them). Counts the files whose name ends with `count_suffix`.
static int remove_tree(const char *dir, const char *count_suffix) {
  int counted = 0;
  DIR *d = opendir(dir);
  if (d) {
    struct dirent *e;
    while ((e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      char path[1024];
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      struct stat st;
      if (lstat(path, &st) != 0) continue;
      if (S_ISDIR(st.st_mode)) {
        counted += remove_tree(path, count_suffix);
        continue;
      }
      size_t n = strlen(e->d_name), ns = strlen(count_suffix);
      counted += n >= ns && !strcmp(e->d_name + n - ns, count_suffix);
      unlink(path);
    }
    closedir(d);
  }
  rmdir(dir);
  return counted;
}

// The number after `"key": ` in the JSON text (NAN when absent).
static double json_number(const char *text, const char *key) {
  char pat[128];
  snprintf(pat, sizeof pat, "\"%s\": ", key);
  const char *p = strstr(text, pat);
  return p ? strtod(p + strlen(pat), NULL) : NAN;
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *t = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (t) t[fread(t, 1, (size_t)n, f)] = 0;
  fclose(f);
  return t;
}

bool bench_cli_job(const char *sidcar, const char *source_dir,
                   double duration_s, bool frames, CliJob *out) {
  memset(out, 0, sizeof *out);
  char dir[] = "/tmp/global_car_bench_cli.XXXXXX";
  if (!mkdtemp(dir)) {
    perror("global_car_bench: mkdtemp");
    return false;
  }
  char urdf[1024], scenario[1024], frames_dir[1100], duration[64], log[1100];
  snprintf(urdf, sizeof urdf, "%s/vehicles/global_car.urdf", source_dir);
  snprintf(scenario, sizeof scenario, "%s/vehicles/startup_flat.yaml",
           source_dir);
  snprintf(frames_dir, sizeof frames_dir, "%s/frames", dir);
  snprintf(duration, sizeof duration, "%.17g", duration_s);
  snprintf(log, sizeof log, "%s/log.txt", dir);
  const char *argv[20];
  int n = 0;
  argv[n++] = sidcar;
  argv[n++] = "run";
  argv[n++] = urdf;
  argv[n++] = "--scenario";
  argv[n++] = scenario;
  argv[n++] = "--record-every";
  argv[n++] = "20";
  argv[n++] = "--output";
  argv[n++] = dir;
  argv[n++] = "--quiet";
  if (duration_s > 0.0) {
    argv[n++] = "--duration";
    argv[n++] = duration;
  }
  if (frames) {
    argv[n++] = "--frames";
    argv[n++] = frames_dir;
    argv[n++] = "--follow";
    argv[n++] = "body";
    argv[n++] = "--arrows";
  }
  argv[n] = NULL;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log,
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid;
  double t0 = now();
  int rc = posix_spawn(&pid, sidcar, &fa, NULL, (char *const *)argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  bool ok = rc == 0 && waitpid(pid, &status, 0) == pid &&
            WIFEXITED(status) && WEXITSTATUS(status) == 0;
  out->process_s = now() - t0;
  char summary[1100];
  snprintf(summary, sizeof summary, "%s/summary.json", dir);
  char *text = ok ? read_text(summary) : NULL;
  if (text) {
    out->load_s = json_number(text, "load_wall_s");
    out->settle_s = json_number(text, "settle_wall_s");
    out->run_s = json_number(text, "wall_time_s");
    free(text);
  } else {
    char *why = read_text(log);
    fprintf(stderr, "global_car_bench: %s run (%s frames) failed: %s\n",
            sidcar, frames ? "with" : "without", why ? why : "no output");
    free(why);
    ok = false;
  }
  out->frames = remove_tree(dir, ".png");
  return ok;
}
