// Backbone curves: linear with stops, and Fritsch-Carlson tables.
#include "sidcar/curve.h"
#include "test.h"

static void test_linear_with_stops(void) {
  scCurve c = sc_curve_linear(1000.0);
  c.compression = (scStop){true, 0.01, 2e6, 2.0};
  c.rebound = (scStop){true, 0.02, 5e5, 3.0};
  scError err = {{0}};
  ENSURE(sc_curve_validate(&c, &err));
  ENSURE_NEAR(sc_curve_force(&c, 0.005), 5.0, 1e-12);
  // compression: k x + c (x - g)^2
  ENSURE_NEAR(sc_curve_force(&c, 0.03), 30.0 + 2e6 * 0.02 * 0.02, 1e-9);
  // rebound pushes back: k x - c (-x - g)^3
  ENSURE_NEAR(sc_curve_force(&c, -0.05), -50.0 - 5e5 * pow(0.03, 3), 1e-9);
  // tangent against a central difference everywhere
  for (double x = -0.08; x <= 0.08; x += 0.0017) {
    double df, h = 1e-7;
    sc_curve_eval(&c, x, &df);
    double fd = (sc_curve_force(&c, x + h) - sc_curve_force(&c, x - h)) / (2 * h);
    ENSURE_NEAR(df, fd, 1e-5 * fabs(fd) + 1e-3);
  }
  // a non-integer exponent goes through pow
  c.compression.exponent = 2.5;
  ENSURE_NEAR(sc_curve_force(&c, 0.05), 50.0 + 2e6 * pow(0.04, 2.5), 1e-9);
}

static void test_table_exact_at_points_and_monotone(void) {
  // A step-like monotone data set: natural cubic splines overshoot here.
  const double x[] = {-0.03, -0.01, 0.0, 0.01, 0.011, 0.02, 0.04};
  const double f[] = {-900.0, -100.0, 0.0, 100.0, 1000.0, 1001.0, 5000.0};
  const size_t n = sizeof x / sizeof x[0];
  scCurve c;
  scError err = {{0}};
  ENSURE(sc_curve_table(&c, x, f, n, &err));
  for (size_t i = 0; i < n; ++i) ENSURE_NEAR(sc_curve_force(&c, x[i]), f[i], 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    double prev = f[i];
    for (int j = 1; j <= 1000; ++j) {
      double xx = x[i] + (x[i + 1] - x[i]) * j / 1000.0;
      double df, fx = sc_curve_eval(&c, xx, &df);
      ENSURE(fx >= prev - 1e-9);                 // monotone
      ENSURE(fx <= f[i + 1] + 1e-9);             // no overshoot
      ENSURE(df >= -1e-9);
      prev = fx;
    }
  }
  // linear extrapolation with the end slope, continuous at the ends
  double d_lo, d_hi;
  sc_curve_eval(&c, x[0], &d_lo);
  sc_curve_eval(&c, x[n - 1], &d_hi);
  ENSURE_NEAR(sc_curve_force(&c, -0.1), f[0] + d_lo * (-0.1 - x[0]), 1e-9);
  ENSURE_NEAR(sc_curve_force(&c, 0.1), f[n - 1] + d_hi * (0.1 - x[n - 1]), 1e-9);
  double df_in;
  sc_curve_eval(&c, x[n - 1] - 1e-9, &df_in);
  ENSURE_NEAR(df_in, d_hi, 1e-3 * fabs(d_hi));
  sc_curve_release(&c);
}

static void test_table_reproduces_smooth_curve(void) {
  // A cubic-Hermite table of a smooth progressive curve converges to it.
  enum { N = 81 };
  double x[N], f[N];
  for (int i = 0; i < N; ++i) {
    x[i] = -0.04 + 0.08 * i / (N - 1);
    f[i] = 5e4 * x[i] + 2e7 * x[i] * x[i] * x[i];
  }
  scCurve c;
  ENSURE(sc_curve_table(&c, x, f, N, NULL));
  for (double xx = -0.04; xx <= 0.04; xx += 0.00037) {
    double exact = 5e4 * xx + 2e7 * xx * xx * xx;
    ENSURE_NEAR(sc_curve_force(&c, xx), exact, 1e-3 * (fabs(exact) + 10.0));
  }
  sc_curve_release(&c);
}

static void test_invalid_curves_are_rejected(void) {
  scCurve c;
  scError err = {{0}};
  const double x_bad[] = {0.0, 0.01, 0.01};
  const double f3[] = {0.0, 1.0, 2.0};
  ENSURE(!sc_curve_table(&c, x_bad, f3, 3, &err));
  ENSURE(strstr(err.message, "point 3") && strstr(err.message, "increase"));
  const double x_nan[] = {0.0, NAN, 0.02};
  ENSURE(!sc_curve_table(&c, x_nan, f3, 3, &err));
  ENSURE(strstr(err.message, "finite"));
  ENSURE(!sc_curve_table(&c, x_bad, f3, 1, &err));
  ENSURE(strstr(err.message, "at least 2"));

  scCurve l = sc_curve_linear(-1.0);
  ENSURE(!sc_curve_validate(&l, &err));
  ENSURE(strstr(err.message, "stiffness k"));
  l = sc_curve_linear(1.0);
  l.compression = (scStop){true, 0.01, 1e6, 0.5};
  ENSURE(!sc_curve_validate(&l, &err));
  ENSURE(strstr(err.message, "compression stop exponent"));
  l.compression = (scStop){true, 0.01, -1.0, 2.0};
  ENSURE(!sc_curve_validate(&l, &err));
  ENSURE(strstr(err.message, "compression stop coefficient"));
  l.compression.enabled = false;
  l.rebound = (scStop){true, INFINITY, 1.0, 2.0};
  ENSURE(!sc_curve_validate(&l, &err));
  ENSURE(strstr(err.message, "rebound stop gap"));
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_linear_with_stops, filter);
  RUN_TEST(test_table_exact_at_points_and_monotone, filter);
  RUN_TEST(test_table_reproduces_smooth_curve, filter);
  RUN_TEST(test_invalid_curves_are_rejected, filter);
  TEST_MAIN_END();
}
