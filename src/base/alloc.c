// Checked allocation with a fault injector (sidcar/alloc.h).
#include "sidcar/alloc.h"

#include <stdint.h>
#include <stdlib.h>

static _Thread_local long fail_countdown; // 0: no injection
static _Thread_local bool failure_hit;

static bool injected_failure(void) {
  if (fail_countdown <= 0) return false;
  if (--fail_countdown > 0) return false;
  failure_hit = true;
  return true;
}

void *sc_calloc(size_t n, size_t size) {
  if (injected_failure()) return NULL;
  if (n == 0 || size == 0) n = size = 1; // a unique pointer, never NULL
  return calloc(n, size);
}

void *sc_realloc(void *p, size_t n, size_t size) {
  if (injected_failure()) return NULL;
  if (size != 0 && n > SIZE_MAX / size) return NULL;
  size_t bytes = n * size;
  return realloc(p, bytes ? bytes : 1);
}

void sc_alloc_fail_at(long k) {
  fail_countdown = k > 0 ? k : 0;
  failure_hit = false;
}

bool sc_alloc_failure_hit(void) { return failure_hit; }
