// All-or-nothing output files (see output_file.h).
#include "sidcar/output_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

bool sc_output_open(scOutputFile *f, const char *path, const char *option,
                    scError *err) {
  memset(f, 0, sizeof f[0]);
  if (strlen(path) + 16 >= sizeof f->path) {
    sc_error_set(err, "option --%s: path is too long", option);
    return false;
  }
  struct stat st;
  size_t len = strlen(path);
  if ((stat(path, &st) == 0 && S_ISDIR(st.st_mode)) || path[len - 1] == '/') {
    sc_error_set(err, "option --%s: '%s' is a directory, not a file name",
                 option, path);
    return false;
  }
  snprintf(f->path, sizeof f->path, "%s", path);
  snprintf(f->tmp_path, sizeof f->tmp_path, "%s.tmp.XXXXXX", path);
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
