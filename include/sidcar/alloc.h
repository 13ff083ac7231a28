/// @file alloc.h
/// Allocation for the library's build paths (sc_sim_create and the kinds it
/// builds, the force registry): calloc/realloc with overflow checks, and a
/// fault injector so that a test can make the k-th allocation fail and see
/// that every failure is reported ("out of memory"), never ignored.
#ifndef SIDCAR_ALLOC_H
#define SIDCAR_ALLOC_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// calloc(n, size); NULL on overflow or when out of memory (or injected).
void *sc_calloc(size_t n, size_t size);
/// realloc(p, n * size); NULL (p untouched) on overflow or out of memory.
void *sc_realloc(void *p, size_t n, size_t size);

/// Test hook (per thread): the k-th sc_calloc/sc_realloc from now fails
/// (k >= 1); k = 0 turns the injection off.
void sc_alloc_fail_at(long k);
/// True once the injected failure has happened.
bool sc_alloc_failure_hit(void);

#ifdef __cplusplus
}
#endif

#endif
