// Output files that appear whole or not at all: written to a temporary
// file beside the target, renamed over it on success, removed on failure.
#ifndef SIDCAR_OUTPUT_FILE_H
#define SIDCAR_OUTPUT_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "sidcar/error.h"

typedef struct scOutputFile {
  char path[4096];     // final name
  char tmp_path[4096]; // temporary name beside it
  FILE *fp;            // open for writing while pending
} scOutputFile;

// The name to write for `path`: `path` itself when it does not exist or is
// a regular file, the file a symbolic link names when that is a regular
// file. Anything else (a directory, a character device such as /dev/null,
// a FIFO, a socket, a link to one of them or to nothing) is refused: an
// output is never renamed onto what is not a regular file. `option` names
// the option in messages (NULL: none).
bool sc_output_resolve(const char *path, const char *option, char *resolved,
                       size_t size, scError *err);
// sc_output_resolve without the name: checks `path` before a long run.
bool sc_output_check(const char *path, const char *option, scError *err);
// Creates the temporary file (beside the resolved name, see above). `option` names the option in messages.
bool sc_output_open(scOutputFile *f, const char *path, const char *option,
                    scError *err);
// Flushes, closes and renames into place.
bool sc_output_commit(scOutputFile *f, scError *err);
// Closes and removes the temporary file (safe to call twice).
void sc_output_discard(scOutputFile *f);

#endif
