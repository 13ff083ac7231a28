// Running gnuplot as a child process (see gnuplot.h).
#include "gnuplot.h"

#include <errno.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

void sc_gnuplot_quote(FILE *out, const char *s) {
  fputc('\'', out);
  for (; *s; ++s) {
    if (*s == '\'') fputc('\'', out);
    fputc(*s, out);
  }
  fputc('\'', out);
}

bool sc_gnuplot_run(const char *script, scError *err) {
  char path[] = "/tmp/sidcar-plot-XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) {
    sc_error_set(err, "plot: cannot create a temporary script: %s",
                 strerror(errno));
    return false;
  }
  size_t len = strlen(script);
  bool wrote = write(fd, script, len) == (ssize_t)len;
  close(fd);
  if (!wrote) {
    unlink(path);
    sc_error_set(err, "plot: cannot write the temporary script");
    return false;
  }
  char *argv[] = {"gnuplot", path, NULL};
  pid_t pid;
  int rc = posix_spawnp(&pid, "gnuplot", NULL, NULL, argv, environ);
  if (rc != 0) {
    unlink(path);
    sc_error_set(err, "plot: cannot run gnuplot (%s); install it with "
                      "tools/setup.sh (Debian package gnuplot-nox)",
                 strerror(rc));
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  unlink(path);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    sc_error_set(err, "plot: gnuplot failed (exit status %d)",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return false;
  }
  return true;
}
