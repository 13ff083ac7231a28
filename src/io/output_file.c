// All-or-nothing output files (see output_file.h).
#include "sidcar/output_file.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

// What an existing non-regular file is, for the message.
static const char *kind_of(mode_t m) {
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISDIR(m)) return "a directory";
  return "not a regular file";
}

static void set_refused(scError *err, const char *option, const char *path,
                        const char *what) {
  if (option)
    sc_error_set(err, "option --%s: '%s' is %s: sidcar replaces only "
                      "regular files (or creates new ones)",
                 option, path, what);
  else
    sc_error_set(err, "'%s' is %s: sidcar replaces only regular files (or "
                      "creates new ones)", path, what);
}

bool sc_output_resolve(const char *path, const char *option, char *resolved,
                       size_t size, scError *err) {
  size_t len = strlen(path);
  if (len == 0 || len >= size) {
    if (option) sc_error_set(err, "option --%s: path is too long or empty",
                             option);
    else sc_error_set(err, "'%s': path is too long or empty", path);
    return false;
  }
  struct stat st;
  if (path[len - 1] == '/' || (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
    if (option)
      sc_error_set(err, "option --%s: '%s' is a directory, not a file name",
                   option, path);
    else
      sc_error_set(err, "'%s' is a directory, not a file name", path);
    return false;
  }
  snprintf(resolved, size, "%s", path);
  if (lstat(path, &st) != 0) return true; // a new file
  if (S_ISREG(st.st_mode)) return true;
  if (!S_ISLNK(st.st_mode)) {
    set_refused(err, option, path, kind_of(st.st_mode));
    return false;
  }
  // A symbolic link: the file it names is replaced (the link stays), if
  // that is a regular file.
  char real[PATH_MAX];
  if (stat(path, &st) != 0 || !realpath(path, real)) {
    set_refused(err, option, path, "a symbolic link to nothing");
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    char what[64];
    snprintf(what, sizeof what, "a symbolic link to %s", kind_of(st.st_mode));
    set_refused(err, option, path, what);
    return false;
  }
  if (strlen(real) >= size) {
    if (option) sc_error_set(err, "option --%s: path is too long", option);
    else sc_error_set(err, "'%s': path is too long", path);
    return false;
  }
  snprintf(resolved, size, "%s", real);
  return true;
}

bool sc_output_check(const char *path, const char *option, scError *err) {
  char resolved[4096];
  return sc_output_resolve(path, option, resolved, sizeof resolved, err);
}

bool sc_output_open(scOutputFile *f, const char *path, const char *option,
                    scError *err) {
  memset(f, 0, sizeof f[0]);
  if (!sc_output_resolve(path, option, f->path, sizeof f->path - 16, err)) {
    f->path[0] = 0;
    return false;
  }
  size_t n = strlen(f->path); // < sizeof f->path - 16
  memcpy(f->tmp_path, f->path, n);
  memcpy(f->tmp_path + n, ".tmp.XXXXXX", sizeof ".tmp.XXXXXX");
  int fd = mkstemp(f->tmp_path);
  if (fd < 0) {
    sc_error_set(err, "option --%s: cannot create '%s': %s", option, path,
                 strerror(errno));
    f->tmp_path[0] = 0;
    return false;
  }
  f->fp = fdopen(fd, "w");
  if (!f->fp) {
    sc_error_set(err, "option --%s: cannot write '%s': %s", option, path,
                 strerror(errno));
    close(fd);
    sc_output_discard(f);
    return false;
  }
  return true;
}

bool sc_output_commit(scOutputFile *f, scError *err) {
  bool ok = true;
  // mkstemp makes the file 0600; give it the usual permissions.
  mode_t mask = umask(0);
  umask(mask);
  chmod(f->tmp_path, 0666 & ~mask);
  if (f->fp) {
    ok = (fflush(f->fp) == 0) && !ferror(f->fp);
    ok = (fclose(f->fp) == 0) && ok;
    f->fp = NULL;
  }
  // What is at the target now may have changed since the open: never
  // rename onto something that is not a regular file.
  struct stat st;
  if (ok && lstat(f->path, &st) == 0 && !S_ISREG(st.st_mode)) {
    set_refused(err, NULL, f->path, kind_of(st.st_mode));
    sc_output_discard(f);
    return false;
  }
  if (ok && rename(f->tmp_path, f->path) != 0) ok = false;
  if (!ok) {
    sc_error_set(err, "cannot write '%s': %s", f->path, strerror(errno));
    sc_output_discard(f);
    return false;
  }
  f->tmp_path[0] = 0;
  return true;
}

void sc_output_discard(scOutputFile *f) {
  if (f->fp) fclose(f->fp);
  f->fp = NULL;
  if (f->tmp_path[0]) unlink(f->tmp_path);
  f->tmp_path[0] = 0;
}
