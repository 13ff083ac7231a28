/// @file error.h
/// Error reports filled by sidcar functions that can fail on user data.
/// A function never aborts on bad input: it returns failure and writes one
/// human-readable line here, naming the file:line, option or parameter.
#ifndef SIDCAR_ERROR_H
#define SIDCAR_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One error message. Zero-initialise; `message[0] == 0` means no error.
typedef struct scError {
  char message[512]; ///< "file:line: what is wrong", NUL-terminated
} scError;

/// Writes a printf-style message into `err` (if not NULL), truncating safely.
void sc_error_set(scError *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/// Prepends "prefix: " to the message already in `err` (if not NULL).
void sc_error_prefix(scError *err, const char *prefix);

#ifdef __cplusplus
}
#endif

#endif
