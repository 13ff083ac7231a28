// Rotation math of the ODE elements (src/ode/rotation.h): the log map near
// 0, near pi and at random rotations (exp(log(R)) = R), and the right
// Jacobian convention against finite differences of the exp map.
#include "rotation.h"
#include "test.h"

static double matrix_diff(const double A[9], const double B[9]) {
  double m = 0.0;
  for (int i = 0; i < 9; ++i)
    if (fabs(A[i] - B[i]) > m) m = fabs(A[i] - B[i]);
  return m;
}

// Deterministic pseudo-random numbers in [-1, 1) (xorshift64).
static unsigned long long rng_state = 0x9E3779B97F4A7C15ull;
static double rnd(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (double)(rng_state >> 11) / 4503599627370496.0 - 1.0;
}

static void random_unit(double n[3]) {
  double l;
  do {
    n[0] = rnd();
    n[1] = rnd();
    n[2] = rnd();
    l = sqrt(sc_vec3_dot(n, n));
  } while (l < 0.1 || l > 1.0);
  for (int i = 0; i < 3; ++i) n[i] /= l;
}

// log(exp(theta)) = theta for angles from 1e-12 rad to just below pi, by
// the quaternion and by the matrix; exp(log(R)) = R.
static void test_log_map_round_trip(void) {
  // 2 atan(0.05) = 0.09991671 rad: where the log leaves its series
  const double angles[] = {
      0.0, 1e-12, 1e-9, 1e-6, 1e-3,        0.0999167,   0.0999168,
      0.1, 1.0,   2.0,  3.0,  M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-9};
  for (size_t a = 0; a < sizeof angles / sizeof angles[0]; ++a) {
    for (int trial = 0; trial < 20; ++trial) {
      double n[3], th[3], q[4], back[3], R[9], R2[9], backm[3];
      random_unit(n);
      for (int i = 0; i < 3; ++i) th[i] = angles[a] * n[i];
      sc_rot_exp_quat(th, q);
      sc_rot_log_quat(q, back, NULL);
      // Quaternion path: to round-off, at any angle.
      for (int i = 0; i < 3; ++i) ENSURE_NEAR(back[i], th[i], 2e-15);
      // Matrix path (Shepperd): as accurate, near pi too.
      sc_quat_to_matrix(q, R);
      sc_rot_log_matrix(R, backm);
      sc_rot_exp_matrix(backm, R2);
      ENSURE_NEAR(matrix_diff(R, R2), 0.0, 8.0 * 2.2e-16); // a few ulp of 1
      for (int i = 0; i < 3; ++i) ENSURE_NEAR(backm[i], th[i], 2e-15);
    }
  }
}

// At exactly pi the log gives an angle of pi (either sign of the axis) and
// exp of it is the same rotation; a quaternion with w < 0 gives the short
// way round; a non-unit quaternion gives the same rotation vector.
static void test_log_map_at_pi_and_sign(void) {
  double n[3] = {1.0 / sqrt(14.0), 2.0 / sqrt(14.0), 3.0 / sqrt(14.0)};
  double q[4] = {0.0, n[0], n[1], n[2]}, th[3], R[9], R2[9];
  sc_rot_log_quat(q, th, NULL);
  ENSURE_NEAR(sqrt(sc_vec3_dot(th, th)), M_PI, 1e-15);
  sc_quat_to_matrix(q, R);
  sc_rot_exp_matrix(th, R2);
  ENSURE(matrix_diff(R, R2) < 1e-15);
  sc_rot_log_matrix(R, th);
  ENSURE_NEAR(sqrt(sc_vec3_dot(th, th)), M_PI, 1e-15);
  ENSURE_NEAR(fabs(sc_vec3_dot(th, n)), M_PI, 1e-14);
  // -q: same rotation; 300 deg about n is -60 deg about n.
  double a = 300.0 * M_PI / 180.0;
  double q3[4] = {cos(a / 2), sin(a / 2) * n[0], sin(a / 2) * n[1],
                  sin(a / 2) * n[2]};
  sc_rot_log_quat(q3, th, NULL);
  for (int i = 0; i < 3; ++i) ENSURE_NEAR(th[i], -M_PI / 3.0 * n[i], 1e-15);
  for (int i = 0; i < 4; ++i) q3[i] *= -1.0000001;
  sc_rot_log_quat(q3, th, NULL);
  for (int i = 0; i < 3; ++i) ENSURE_NEAR(th[i], -M_PI / 3.0 * n[i], 1e-15);
}

// Random rotations through the matrix: exp(log(R)) = R.
static void test_random_rotations(void) {
  for (int trial = 0; trial < 10000; ++trial) {
    double q[4] = {rnd(), rnd(), rnd(), rnd()};
    double l = sc_quat_norm(q);
    if (l < 0.1) continue;
    for (int i = 0; i < 4; ++i) q[i] /= l;
    double R[9], R2[9], th[3];
    sc_quat_to_matrix(q, R);
    sc_rot_log_matrix(R, th);
    ENSURE(sqrt(sc_vec3_dot(th, th)) <= M_PI + 1e-15);
    sc_rot_exp_matrix(th, R2);
    ENSURE(matrix_diff(R, R2) < 2e-15);
    double qb[4];
    sc_quat_from_matrix(R, qb);
    double s = (qb[0] * q[0] < 0.0) ? -1.0 : 1.0; // q and -q
    for (int i = 0; i < 4; ++i) ENSURE_NEAR(s * qb[i], q[i], 1e-15);
  }
}

// The right Jacobian: R(theta)^T dR/dtheta . u = [J_r(theta) u]x, checked
// by a central difference; J_r^{-1} J_r = I; the closed-form coefficient
// against its series at the switch, and 1/pi^2 at pi.
static void test_right_jacobian_by_finite_differences(void) {
  const double h = 1e-6;
  const double angles[] = {1e-7, 0.3, 1.5, 2.5, 3.0, M_PI - 1e-4};
  for (size_t a = 0; a < sizeof angles / sizeof angles[0]; ++a) {
    for (int trial = 0; trial < 10; ++trial) {
      double n[3], u[3], th[3], tp[3], tm[3];
      random_unit(n);
      random_unit(u);
      for (int i = 0; i < 3; ++i) {
        th[i] = angles[a] * n[i];
        tp[i] = th[i] + h * u[i];
        tm[i] = th[i] - h * u[i];
      }
      double R[9], Rp[9], Rm[9], D[9];
      sc_rot_exp_matrix(th, R);
      sc_rot_exp_matrix(tp, Rp);
      sc_rot_exp_matrix(tm, Rm);
      // W = R^T (Rp - Rm) / (2h) = [omega]x, omega = J_r u.
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double s = 0.0;
          for (int k = 0; k < 3; ++k)
            s += R[3 * k + i] * (Rp[3 * k + j] - Rm[3 * k + j]);
          D[3 * i + j] = s / (2.0 * h);
        }
      double w_fd[3] = {0.5 * (D[7] - D[5]), 0.5 * (D[2] - D[6]),
                        0.5 * (D[3] - D[1])};
      double w[3], back[3];
      sc_rot_jr(th, u, w);
      // error: h^2 (third derivative ~1) + eps / h
      for (int i = 0; i < 3; ++i) ENSURE_NEAR(w[i], w_fd[i], 1e-9);
      double t = sqrt(sc_vec3_dot(th, th));
      sc_rot_jr_inv(th, sc_rot_jr_inv_coef(t), w, back);
      for (int i = 0; i < 3; ++i) ENSURE_NEAR(back[i], u[i], 1e-12);
      // J_r^{-T}: (J_r^{-T} m) . (J_r u) = m . u for any m.
      double m[3], tm3[3];
      random_unit(m);
      sc_rot_jr_inv_transpose(th, sc_rot_jr_inv_coef(t), m, tm3);
      ENSURE_NEAR(sc_vec3_dot(tm3, w), sc_vec3_dot(m, u), 1e-12);
      // the log map's coefficient equals the closed form
      double q[4], th2[3], coef;
      sc_rot_exp_quat(th, q);
      sc_rot_log_quat(q, th2, &coef);
      ENSURE_NEAR(coef, sc_rot_jr_inv_coef(t), 1e-13);
    }
  }
  // series vs closed form on both sides of the switch at 1e-2 rad
  double below = sc_rot_jr_inv_coef(0.01 - 1e-12);
  double above = sc_rot_jr_inv_coef(0.01 + 1e-12);
  ENSURE_NEAR(below, above, 1e-12);
  ENSURE_NEAR(sc_rot_jr_inv_coef(0.0), 1.0 / 12.0, 1e-17);
  ENSURE_NEAR(sc_rot_jr_inv_coef(M_PI), 1.0 / (M_PI * M_PI), 1e-15);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_log_map_round_trip, filter);
  RUN_TEST(test_log_map_at_pi_and_sign, filter);
  RUN_TEST(test_random_rotations, filter);
  RUN_TEST(test_right_jacobian_by_finite_differences, filter);
  TEST_MAIN_END();
}
