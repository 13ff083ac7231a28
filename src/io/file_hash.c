// FNV-1a 64 of a file's bytes (sidcar/file_hash.h).
#include "sidcar/file_hash.h"

#include <stdio.h>

void sc_file_hash(const char *path, char out[17]) {
  out[0] = 0;
  FILE *fp = path ? fopen(path, "rb") : NULL;
  if (!fp) return;
  unsigned long long h = 1469598103934665603ULL;
  int ch;
  while ((ch = fgetc(fp)) != EOF) {
    h ^= (unsigned char)ch;
    h *= 1099511628211ULL;
  }
  fclose(fp);
  snprintf(out, 17, "%016llx", h);
}
