// "%.9g" without printf (format_g9.h).
#include "sidcar/format_g9.h"

#include <math.h>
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

// Writes the digits of n (no sign) and returns how many.
static int put_uint(unsigned long n, char *out) {
  char tmp[24];
  int k = 0;
  do {
    tmp[k++] = (char)('0' + n % 10);
    n /= 10;
  } while (n);
  for (int i = 0; i < k; ++i) out[i] = tmp[k - 1 - i];
  return k;
}

// The nine digits of d in [1e8, 1e9), two at a time.
static void put_nine(unsigned long d, char dig[9]) {
  static const char kPairs[201] =
      "00010203040506070809101112131415161718192021222324252627282930313233"
      "34353637383940414243444546474849505152535455565758596061626364656667"
      "6869707172737475767778798081828384858687888990919293949596979899";
  for (int i = 7; i >= 1; i -= 2) {
    unsigned long r = d % 100;
    d /= 100;
    dig[i] = kPairs[2 * r];
    dig[i + 1] = kPairs[2 * r + 1];
  }
  dig[0] = (char)('0' + d);
}

size_t sc_format_g9(double v, char out[SC_G9_MAX]) {
  if (!isfinite(v)) return fallback(v, out);
  const double given = v;
  char *p = out;
  if (signbit(v)) *p++ = '-', v = -v;
  if (v == 0.0) {
    *p++ = '0';
    *p = '\0';
    return (size_t)(p - out);
  }
  // Nine significant digits: d = round(v 10^(8 - x)) in [1e8, 1e9). The
  // decimal exponent from the binary one (frexp: v = m 2^e, m in [0.5, 1)):
  // floor((e - 1) log10(2)) is x or x - 1, and the scaled value says which
  // (log10 cost a third of the call).
  int e2;
  frexp(v, &e2);
  int x = (int)floor((e2 - 1) * 0.30102999566398120);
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
  double fl = floor(s), frac = s - fl;
  if (fabs(frac - 0.5) < kTieMargin) return fallback(given, out);
  unsigned long d = (unsigned long)fl + (frac > 0.5);
  if (d >= 1000000000UL) d /= 10, ++x; // 999999999.5 rounded up
  // %g: exponent style when x < -4 or x >= 9, trailing zeros dropped.
  char dig[10];
  put_nine(d, dig);
  int nd = 9;
  while (nd > 1 && dig[nd - 1] == '0') --nd;
  if (x < -4 || x >= 9) {
    *p++ = dig[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, dig + 1, (size_t)nd - 1);
      p += nd - 1;
    }
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    int ax = x < 0 ? -x : x;
    if (ax < 10) *p++ = '0';
    p += put_uint((unsigned long)ax, p);
  } else if (x >= 0) {
    // x + 1 digits before the point.
    int before = x + 1;
    for (int i = 0; i < before; ++i) *p++ = i < nd ? dig[i] : '0';
    if (nd > before) {
      *p++ = '.';
      memcpy(p, dig + before, (size_t)(nd - before));
      p += nd - before;
    }
  } else { // -4 <= x < 0: 0.000ddd
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -x - 1; ++i) *p++ = '0';
    memcpy(p, dig, (size_t)nd);
    p += nd;
  }
  *p = '\0';
  return (size_t)(p - out);
}
