// Output files that appear whole or not at all: written to a temporary
// file beside the target, renamed over it on success, removed on failure.
#ifndef SIDCAR_OUTPUT_FILE_H
#define SIDCAR_OUTPUT_FILE_H

#include <stdbool.h>
#include <stdio.h>

#include "sidcar/error.h"

typedef struct scOutputFile {
  char path[4096];     // final name
  char tmp_path[4096]; // temporary name beside it
  FILE *fp;            // open for writing while pending
} scOutputFile;

// Creates the temporary file. `option` names the option in messages.
bool sc_output_open(scOutputFile *f, const char *path, const char *option,
                    scError *err);
// Flushes, closes and renames into place.
bool sc_output_commit(scOutputFile *f, scError *err);
// Closes and removes the temporary file (safe to call twice).
void sc_output_discard(scOutputFile *f);

#endif
