// Error messages: fixed buffer, never allocates, always NUL-terminated.
#include "sidcar/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void sc_error_set(scError *err, const char *fmt, ...) {
  if (!err) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
}

void sc_error_prefix(scError *err, const char *prefix) {
  if (!err) return;
  // Shift the old message right (truncating its end) and write the prefix.
  size_t cap = sizeof err->message - 1;
  size_t plen = strlen(prefix) + 2;
  if (plen > cap) plen = cap;
  size_t old = strlen(err->message);
  if (old > cap - plen) old = cap - plen;
  memmove(err->message + plen, err->message, old);
  err->message[plen + old] = 0;
  memcpy(err->message, prefix, plen - 2 < cap ? plen - 2 : cap);
  if (plen >= 2) {
    err->message[plen - 2] = ':';
    err->message[plen - 1] = ' ';
  }
}
