// sc_format_g9 (sidcar/format_g9.h) against snprintf's "%.9g": byte for
// byte on the edge cases (zeros, signs, powers of ten, the style switch at
// 1e-4 and 1e9, values that round up to the next power of ten, ties,
// subnormals, the largest and smallest doubles, non-finite) and on two
// million values drawn from a fixed seed: random bit patterns (every
// exponent) and decimal-looking values like a recorder's (a few digits at
// every scale, where ties of the ninth digit are common). And its decimal
// exponent from the binary one, in integers, for every exponent.
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/format_g9.h"
#include "../test.h"

static long g_checked, g_wrong;

static void check(double v) {
  char want[64], got[SC_G9_MAX];
  snprintf(want, sizeof want, "%.9g", v);
  size_t n = sc_format_g9(v, got);
  ++g_checked;
  if (strcmp(want, got) != 0 || n != strlen(want)) {
    if (g_wrong++ < 10)
      fprintf(stderr, "  %a: snprintf '%s', sc_format_g9 '%s'\n", v, want,
              got);
  }
}

static uint64_t g_state = 0x9E3779B97F4A7C15ULL;
static uint64_t next64(void) { // splitmix64
  uint64_t z = (g_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

static void test_edge_cases(void) {
  const double edge[] = {0.0, -0.0, 1.0, -1.0, 0.5, 0.1, 1e-4, 9.99999999e-5,
                         0.000099999999995, 1e9, 999999999.0, 999999999.5,
                         999999999.4, 1e8, 99999999.95, 123456789.5,
                         0.1234567895, 1e-5, 1e22, 1e23, 1e-22, 1e-23,
                         5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                         4.35, 2.675, 1.0000000005, 1e300, 1e-300,
                         INFINITY, -INFINITY, NAN, 12.5, 0.125, 3.14159265358979};
  for (size_t i = 0; i < sizeof edge / sizeof edge[0]; ++i) {
    check(edge[i]);
    check(-edge[i]);
  }
  for (int e = -330; e <= 310; ++e) {
    double p = pow(10.0, e);
    check(p), check(nextafter(p, 0)), check(nextafter(p, INFINITY));
    check(5 * p), check(0.5 * p);
  }
  printf("  %ld edge values, %ld differ\n", g_checked, g_wrong);
  ENSURE(g_wrong == 0);
}

static void test_random_values(void) {
  g_checked = g_wrong = 0;
  for (long i = 0; i < 1000000; ++i) {
    uint64_t bits = next64();
    double v;
    memcpy(&v, &bits, sizeof v);
    check(v);
  }
  for (long i = 0; i < 1000000; ++i) {
    // a few significant digits at a random scale: 1.25, 0.000375, 1.5e6
    int digits = 1 + (int)(next64() % 12), scale = (int)(next64() % 40) - 20;
    double m = (double)(next64() % (uint64_t)pow(10, digits));
    check((next64() & 1 ? -1 : 1) * m * pow(10.0, scale - digits));
  }
  printf("  %ld random values, %ld differ\n", g_checked, g_wrong);
  ENSURE(g_wrong == 0);
}

// The decimal exponent in integers equals floor(k log10(2)) for every k
// whose 2^k a double can hold, and a little beyond (k log10(2) is an
// integer only at k = 0, and floor of the double product is exact here:
// its rounding, 1e-13 at |k| = 1100, is far below the 4.5e-4 nearest any
// k log10(2) comes to an integer in this range).
static void test_floor_log10_pow2(void) {
  int wrong = 0;
  for (int k = -1100; k <= 1100; ++k)
    wrong += sc_g9_floor_log10_pow2(k) != (int)floor(k * log10(2.0));
  printf("  k in [-1100, 1100]: %d differ\n", wrong);
  ENSURE(wrong == 0);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_floor_log10_pow2, filter);
  RUN_TEST(test_edge_cases, filter);
  RUN_TEST(test_random_values, filter);
  TEST_MAIN_END();
}
