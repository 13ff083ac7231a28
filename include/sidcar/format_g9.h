/// @file format_g9.h
/// A double formatted exactly as printf's "%.9g" does (C locale), several
/// times faster: the recorder writes a row of hundreds of columns every few
/// steps, and glibc's %g was most of the recording's cost. Byte-identical
/// output (tests/io/format_g9_test.c compares it with snprintf on
/// millions of values); the rare value whose ninth digit cannot be decided
/// from one correctly rounded scaling goes to snprintf itself.
#ifndef SIDCAR_FORMAT_G9_H
#define SIDCAR_FORMAT_G9_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Room for any "%.9g" of a double, with the terminating NUL.
#define SC_G9_MAX 32

/// Writes "%.9g" of v into out (at least SC_G9_MAX bytes), NUL-terminated;
/// returns its length.
size_t sc_format_g9(double v, char out[SC_G9_MAX]);

/// floor(k log10(2)) in integers: k 78913 / 2^18 (78913 / 2^18 is log10(2)
/// less 7.9e-7), exact for |k| <= 1650, which holds every binary exponent
/// of a double (tests/io/format_g9_test.c checks them all against
/// floor(k log10(2))). The decimal exponent of sc_format_g9, without libm.
static inline int sc_g9_floor_log10_pow2(int k) {
  // (k + 2^18) 78913 / 2^18 = k 78913 / 2^18 + 78913: non-negative, so
  // the shift floors, without a branch on k's sign
  return (int)((((long long)k + 262144) * 78913) >> 18) - 78913;
}

#ifdef __cplusplus
}
#endif

#endif
