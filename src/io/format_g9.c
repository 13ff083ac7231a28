// "%.9g" without printf (format_g9.h).
#include "sidcar/format_g9.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

// 10^0 .. 10^22: exact in a double.
static const double kPow10[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The fraction of the scaled value must be this far from one half for the
// rounding to be certain: the scaling's one rounding moves it by at most
// half an ulp of ~1e9, 6e-8.
static const double kTieMargin = 1e-6;

// v 10^shift with one rounding, |shift| <= 22.
static double scale(double v, int shift) {
  return shift >= 0 ? v * kPow10[shift] : v / kPow10[-shift];
}

static size_t fallback(double v, char *out) {
  int n = snprintf(out, SC_G9_MAX, "%.9g", v);
  return n > 0 ? (size_t)n : 0;
}

// The nine digits of d in [1e8, 1e9), two at a time, as two independent
// halves (d / 10^4 and d % 10^4: shorter chains of multiplications).
static void put_nine(uint32_t d, char dig[9]) {
  static const char kPairs[201] =
      "00010203040506070809101112131415161718192021222324252627282930313233"
      "34353637383940414243444546474849505152535455565758596061626364656667"
      "6869707172737475767778798081828384858687888990919293949596979899";
  uint32_t hi = d / 10000, lo = d % 10000; // 5 and 4 digits
  uint32_t h1 = hi / 100, h2 = hi % 100, l1 = lo / 100, l2 = lo % 100;
  uint32_t h0 = h1 / 100;
  h1 %= 100;
  dig[0] = (char)('0' + h0);
  memcpy(dig + 1, kPairs + 2 * h1, 2);
  memcpy(dig + 3, kPairs + 2 * h2, 2);
  memcpy(dig + 5, kPairs + 2 * l1, 2);
  memcpy(dig + 7, kPairs + 2 * l2, 2);
}

// Significant digits of d in [1e8, 1e9) once its trailing zeros go.
static int significant(uint32_t d) {
  int nd = 9;
  while (nd > 1 && d % 10 == 0) d /= 10, --nd;
  return nd;
}

// The output is assembled with copies of fixed sizes (16 bytes of digits,
// 8 of zeros), which the compiler turns into a few moves instead of
// memcpy calls; they stay inside out's SC_G9_MAX bytes (the longest text
// is 16 bytes long, written from at most its 7th byte).
size_t sc_format_g9(double v, char out[SC_G9_MAX]) {
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  int biased = (int)((bits >> 52) & 0x7ff);
  // inf and NaN; and subnormals, whose scale is out of range anyway
  if (biased == 0x7ff) return fallback(v, out);
  const double given = v;
  char *p = out;
  if (bits >> 63) *p++ = '-', v = -v;
  if (v == 0.0) {
    *p++ = '0';
    *p = '\0';
    return (size_t)(p - out);
  }
  if (biased == 0) return fallback(given, out);
  // Nine significant digits: d = round(v 10^(8 - x)) in [1e8, 1e9). The
  // decimal exponent from the binary one (v = m 2^e, m in [0.5, 1), as
  // frexp gives it, read from the bits): floor((e - 1) log10(2)) is x or
  // x - 1, and the scaled value says which (sc_g9_floor_log10_pow2).
  int e2 = biased - 1022;
  int x = sc_g9_floor_log10_pow2(e2 - 1);
  int shift = 8 - x;
  if (shift < -21 || shift > 22) return fallback(given, out);
  double s = scale(v, shift);
  if (s < 1e8) { // (kept for safety: the estimate is never above x)
    ++shift, --x;
    if (shift > 22) return fallback(given, out);
    s = scale(v, shift);
  } else if (s >= 1e9) { // the estimate was x - 1
    --shift, ++x;
    s = scale(v, shift);
  }
  uint32_t fl = (uint32_t)s; // s in [1e8, 1e9): floor
  double frac = s - (double)fl;
  if (fabs(frac - 0.5) < kTieMargin) return fallback(given, out);
  uint32_t d = fl + (frac > 0.5);
  if (d >= 1000000000u) d /= 10, ++x; // 999999999.5 rounded up
  // %g: exponent style when x < -4 or x >= 9, trailing zeros dropped.
  char dig[16];
  memcpy(dig + 8, "00000000", 8);
  put_nine(d, dig);
  int nd = significant(d);
  if (x < -4 || x >= 9) {
    // d.ddddddde+XX: the digits shifted one place for the point.
    *p = dig[0];
    memcpy(p + 2, dig + 1, 8);
    p[1] = '.';
    p += nd > 1 ? nd + 1 : 1;
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    int ax = x < 0 ? -x : x;
    if (ax >= 100) *p++ = (char)('0' + ax / 100), ax %= 100;
    *p++ = (char)('0' + ax / 10);
    *p++ = (char)('0' + ax % 10);
  } else if (x >= 0) {
    // x + 1 digits before the point (the zeros after nd are digits too),
    // the rest after it.
    int before = x + 1;
    memcpy(p, dig, 16);
    if (nd > before) {
      memcpy(p + before + 1, dig + before, 8);
      p[before] = '.';
      p += nd + 1;
    } else {
      p += before;
    }
  } else { // -4 <= x < 0: 0.000ddd
    memcpy(p, "0.000000", 8);
    memcpy(p + 1 - x, dig, 16);
    p += 1 - x + nd;
  }
  *p = '\0';
  return (size_t)(p - out);
}
