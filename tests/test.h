// A minimal test harness in the manner of Box2D's: ENSURE macros that print
// file:line and what failed, and RUN_TEST that counts. No framework.
#ifndef SIDCAR_TEST_H
#define SIDCAR_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int test_failures = 0;
static int test_current_failed = 0;

#define ENSURE(cond)                                                      \
  do {                                                                    \
    if (!(cond)) {                                                        \
      fprintf(stderr, "%s:%d: ENSURE failed: %s\n", __FILE__, __LINE__,   \
              #cond);                                                     \
      test_current_failed = 1;                                            \
      return;                                                             \
    }                                                                     \
  } while (0)

// |a - b| <= tol, reporting both values.
#define ENSURE_NEAR(a, b, tol)                                            \
  do {                                                                    \
    double ea_ = (a), eb_ = (b), et_ = (tol);                             \
    if (!(fabs(ea_ - eb_) <= et_)) {                                      \
      fprintf(stderr, "%s:%d: ENSURE_NEAR failed: %s = %.12g, %s = %.12g," \
              " |diff| = %.3g > %.3g\n", __FILE__, __LINE__, #a, ea_, #b,  \
              eb_, fabs(ea_ - eb_), et_);                                 \
      test_current_failed = 1;                                            \
      return;                                                             \
    }                                                                     \
  } while (0)

// |a/b - 1| <= rel.
#define ENSURE_REL(a, b, rel) ENSURE_NEAR((a), (b), (rel) * fabs(b))

#define RUN_TEST(fn, filter)                                              \
  do {                                                                    \
    if (!(filter) || strstr(#fn, (filter))) {                             \
      test_current_failed = 0;                                            \
      fn();                                                               \
      printf("%-48s %s\n", #fn, test_current_failed ? "FAILED" : "ok");  \
      test_failures += test_current_failed;                               \
    }                                                                     \
  } while (0)

#define TEST_MAIN_END()                                                   \
  do {                                                                    \
    return test_failures ? 1 : 0;                                         \
  } while (0)

#endif
