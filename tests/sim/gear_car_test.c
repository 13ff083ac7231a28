// sidcar:gear for a car's gearbox and differential: a mesh in a moving
// housing, bevel gears and an open differential, gear selection with a
// synchronizer's speed match, and the recorded mesh torque.
#include <stdio.h>

#include "sidcar/pose.h"
#include "sidcar/sim.h"
#include "../test.h"

static scModel *load(const char *xml) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), "gears.urdf",
                                         NULL, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  return m;
}

static scSim *start(const scModel *m, double dt) {
  scSimOptions o = sc_sim_default_options();
  o.gravity[2] = 0.0;
  o.dt = dt;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

// A link's rate about a world axis [rad/s].
static double rate(const scSim *s, int link, const double axis[3]) {
  double w[3];
  sc_sim_link_angular_velocity(s, link, w);
  return dot3(w, axis);
}

static void torque(scSim *s, int link, const double axis[3], double t) {
  double tq[3] = {axis[0] * t, axis[1] * t, axis[2] * t};
  sc_sim_add_link_torque(s, link, tq);
}

static const double *probe(const scSim *s, const char *name) {
  for (int i = 0; i < sc_sim_probe_count(s); ++i)
    if (strcmp(sc_sim_probe_name(s, i), name) == 0)
      return sc_sim_probe_source(s, i);
  return NULL;
}

#define INERTIA(m, ixx, iyy, izz)                                          \
  "<inertial><mass value=\"" #m "\"/><inertia ixx=\"" #ixx "\" ixy=\"0\" " \
  "ixz=\"0\" iyy=\"" #iyy "\" iyz=\"0\" izz=\"" #izz "\"/></inertial>"

// --- 1. a mesh in a free-floating housing ----------------------------------

// Two gears on a housing that floats freely (no gravity): b 0.1 m from a,
// ratio -0.5. With `welded`, the gears are fixed to the housing: one rigid
// body, the baseline for ODE's own integration of a tumbling body.
static scModel *floating_box(bool welded) {
  static char xml[4096];
  const char *hinge = welded ? "fixed" : "continuous";
  snprintf(xml, sizeof xml,
    "<robot name=\"box\"><link name=\"world\"/>\n"
    "<joint name=\"float\" type=\"floating\"><parent link=\"world\"/>"
    "<child link=\"housing\"/></joint>\n"
    "<link name=\"housing\">" INERTIA(5, 0.05, 0.08, 0.1) "</link>\n"
    "<joint name=\"a\" type=\"%s\"><parent link=\"housing\"/>"
    "<child link=\"ga\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "<link name=\"ga\">" INERTIA(1, 0.002, 0.002, 0.004) "</link>\n"
    "<joint name=\"b\" type=\"%s\"><parent link=\"housing\"/>"
    "<child link=\"gb\"/><origin xyz=\"0.1 0 0.02\"/><axis xyz=\"0 0 1\"/>"
    "</joint>\n"
    "<link name=\"gb\">" INERTIA(2, 0.006, 0.006, 0.012) "</link>\n"
    "%s</robot>\n", hinge, hinge,
    welded ? "" : "<sidcar:gear name=\"mesh\" joint1=\"a\" joint2=\"b\" "
                  "ratio=\"-0.5\"/>");
  return load(xml);
}

// 0.3 s of external torques set the housing tumbling and gear a turning;
// then 2.7 s of internal torques only (a motor between gear a and the
// housing, 0.3 N m at 3 Hz): the angular momentum must stay.
static void run_box(bool welded, double dt, double *worst_ratio,
                    double *drift, double *lmag) {
  scModel *m = floating_box(welded);
  scSim *s = m ? start(m, dt) : NULL;
  *worst_ratio = *drift = *lmag = NAN;
  if (!s) return;
  int lh = sc_model_link_index(m, "housing"), la = sc_model_link_index(m, "ga");
  int lb = sc_model_link_index(m, "gb");
  const double kick[3] = {1.0, -0.6, 0.8}, origin[3] = {0, 0, 0};
  double L0[3] = {0, 0, 0}, worst = 0.0, dmax = 0.0;
  scError err = {{0}};
  long n = lround(3.0 / dt), n0 = lround(0.3 / dt);
  for (long i = 0; i < n; ++i) {
    double t = i * dt, z[3] = {0, 0, 1}, axis[3];
    scPose ph = sc_sim_link_pose(s, lh);
    sc_quat_rotate(ph.q, z, axis);
    if (t < 0.3) {
      torque(s, lh, kick, 1.0);
      torque(s, la, axis, 0.2);
    } else {
      double tm = 0.3 * sin(2.0 * M_PI * 3.0 * t);
      torque(s, la, axis, tm);
      torque(s, lh, axis, -tm);
    }
    if (!sc_sim_step(s, &err)) break;
    sc_quat_rotate(sc_sim_link_pose(s, lh).q, z, axis);
    double wh = rate(s, lh, axis);
    double r1 = rate(s, la, axis) - wh, r2 = rate(s, lb, axis) - wh;
    worst = fmax(worst, fabs(r2 + 0.5 * r1));
    double L[3];
    sc_sim_angular_momentum(s, origin, L);
    if (i == n0) memcpy(L0, L, sizeof L);
    if (i > n0) {
      double d[3] = {L[0] - L0[0], L[1] - L0[1], L[2] - L0[2]};
      dmax = fmax(dmax, norm3(d));
    }
  }
  *worst_ratio = worst;
  *drift = dmax;
  *lmag = norm3(L0);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// The relative rates keep the ratio and the angular momentum stays; both
// errors are ODE's integration, as halving dt shows: the rate error is the
// ERP's correction of the position drift (second order in dt), the
// momentum drift that of ODE's first-order rotation step (first order:
// the rigid baseline drifts alike). A mesh impulse that was not internal
// would leave a drift that does not shrink with dt.
static void test_moving_housing(void) {
  double worst[2], drift[2], lmag[2], w0, drift0, lmag0;
  for (int k = 0; k < 2; ++k) {
    double dt = k ? 5e-5 : 1e-4;
    run_box(false, dt, &worst[k], &drift[k], &lmag[k]);
    run_box(true, dt, &w0, &drift0, &lmag0);
    printf("  dt %g s: (w_b - w_h).a + 0.5 (w_a - w_h).a worst %.2g rad/s; "
           "|L| %.4f N m s, drift %.2g (rigid baseline %.2g)\n", dt,
           worst[k], lmag[k], drift[k], drift0);
  }
  ENSURE(worst[0] < 1e-5 && worst[1] < 0.3 * worst[0]);
  ENSURE(drift[0] < 5e-3 * lmag[0]);
  ENSURE(drift[1] > 0.4 * drift[0] && drift[1] < 0.6 * drift[0]);
}

// --- 2. bevel gears and an open differential --------------------------------

// Two shafts on the world: a about z through the origin, b about
// (sin(angle), 0, cos(angle)) through (0, 0, 0.05) (the lines meet at the
// origin... or pass `skew` m apart).
static scModel *bevel_pair(double angle, double ratio, double skew) {
  static char xml[4096];
  snprintf(xml, sizeof xml,
    "<robot name=\"bevel\"><link name=\"world\"/>\n"
    "<joint name=\"a\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"ga\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "<link name=\"ga\">" INERTIA(1, 0.003, 0.003, 0.004) "</link>\n"
    "<joint name=\"b\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"gb\"/><origin xyz=\"%.17g %.17g %.17g\"/>"
    "<axis xyz=\"%.17g 0 %.17g\"/></joint>\n"
    "<link name=\"gb\">" INERTIA(1, 0.002, 0.002, 0.002) "</link>\n"
    "<sidcar:gear name=\"mesh\" joint1=\"a\" joint2=\"b\" "
    "ratio=\"%.17g\"/></robot>\n",
    0.05 * sin(angle), skew, 0.05 * cos(angle), sin(angle), cos(angle),
    ratio);
  return load(xml);
}

// Gear a driven by 0.05 N m for 1 s: b's rate and its angle follow the
// ratio (the angle shows that ODE's phase error agrees with its velocity
// row: a wrong sign would make the ERP fight the mesh).
static void test_bevel_ratio_and_sign(void) {
  const double angles[] = {M_PI / 2, M_PI / 2, M_PI / 3, M_PI / 3};
  const double ratios[] = {-0.5, 0.5, -1.6, -0.7};
  for (int c = 0; c < 4; ++c) {
    scModel *m = bevel_pair(angles[c], ratios[c], 0.0);
    ENSURE(m);
    scSim *s = start(m, 1e-4);
    ENSURE(s);
    int la = sc_model_link_index(m, "ga"), lb = sc_model_link_index(m, "gb");
    double az[3] = {0, 0, 1}, ab[3] = {sin(angles[c]), 0, cos(angles[c])};
    double th_a = 0, th_b = 0, worst = 0;
    scError err = {{0}};
    for (int i = 0; i < 10000; ++i) {
      torque(s, la, az, 0.05);
      ENSURE(sc_sim_step(s, &err));
      double ra = rate(s, la, az), rb = rate(s, lb, ab);
      th_a += ra * 1e-4;
      th_b += rb * 1e-4;
      worst = fmax(worst, fabs(rb - ratios[c] * ra));
    }
    double ra = rate(s, la, az);
    printf("  bevel %.0f deg, ratio %+.2f: rate a %.4f rad/s, b/a %+.9f; "
           "angle b/a %+.9f; worst rate error %.2g rad/s\n",
           angles[c] * 180 / M_PI, ratios[c], ra, rate(s, lb, ab) / ra,
           th_b / th_a, worst);
    ENSURE(ra > 1.0);
    ENSURE(worst < 1e-6 * fabs(ra));
    ENSURE_NEAR(th_b / th_a, ratios[c], 1e-6);
    sc_sim_destroy(s);
    sc_model_free(m);
  }
}

// Gears whose axes are fixed in two different free bodies have no housing.
static void test_no_common_housing(void) {
  static const char xml[] =
    "<robot name=\"two\"><link name=\"world\"/>\n"
    "<joint name=\"fa\" type=\"floating\"><parent link=\"world\"/>"
    "<child link=\"ha\"/></joint>\n"
    "<link name=\"ha\">" INERTIA(1, 0.01, 0.01, 0.01) "</link>\n"
    "<joint name=\"fb\" type=\"floating\"><parent link=\"world\"/>"
    "<child link=\"hb\"/><origin xyz=\"0.1 0 0\"/></joint>\n"
    "<link name=\"hb\">" INERTIA(1, 0.01, 0.01, 0.01) "</link>\n"
    "<joint name=\"a\" type=\"continuous\"><parent link=\"ha\"/>"
    "<child link=\"ga\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "<link name=\"ga\">" INERTIA(1, 0.01, 0.01, 0.01) "</link>\n"
    "<joint name=\"b\" type=\"continuous\"><parent link=\"hb\"/>"
    "<child link=\"gb\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "<link name=\"gb\">" INERTIA(1, 0.01, 0.01, 0.01) "</link>\n"
    "<sidcar:gear name=\"mesh\" joint1=\"a\" joint2=\"b\" "
    "ratio=\"-1\"/></robot>\n";
  scModel *m = load(xml);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  ENSURE(!s);
  printf("  refused: %s\n", err.message);
  ENSURE(strstr(err.message, "gears.urdf:10:") &&
         strstr(err.message, "not fixed in one body"));
  sc_model_free(m);
}

static void test_bevel_refusals(void) {
  static const struct { double angle, ratio, skew; const char *why; } c[] = {
      {M_PI / 2, -0.5, 1e-3, "neither parallel nor intersecting"},
      {M_PI / 3, 0.7, 0.0, "obtuse"},
  };
  for (int k = 0; k < 2; ++k) {
    scModel *m = bevel_pair(c[k].angle, c[k].ratio, c[k].skew);
    ENSURE(m);
    scSimOptions o = sc_sim_default_options();
    scError err = {{0}};
    scSim *s = sc_sim_create(m, &o, &err);
    ENSURE(!s);
    printf("  refused: %s\n", err.message);
    ENSURE(strstr(err.message, c[k].why) && strstr(err.message, "gears.urdf:"));
    sc_model_free(m);
  }
}

// An open differential in a housing fixed to the world: the carrier turns
// about y; the spider (ring pinion) on a pin across the carrier (axis x
// through its centre); the side gears on the housing, coaxial with the
// carrier, each with its own inertia and a viscous load; two bevel meshes.
static const double kSpider = 0.625; // spider / side pitch radius
static const double kJc = 0.02, kJs = 2e-5, kMs = 0.1, kDs = 0.03;

static scModel *open_diff(double jl, double jr, double cl, double cr) {
  static char xml[8192];
  snprintf(xml, sizeof xml,
    "<robot name=\"diff\"><link name=\"world\"/>\n"
    "<joint name=\"carrier_bearing\" type=\"continuous\"><parent "
    "link=\"world\"/><child link=\"carrier\"/><axis xyz=\"0 1 0\"/>"
    "</joint>\n"
    "<link name=\"carrier\"><inertial><mass value=\"3\"/><inertia "
    "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" "
    "izz=\"0.01\"/></inertial></link>\n"
    "<joint name=\"spider_pin\" type=\"continuous\"><parent "
    "link=\"carrier\"/><child link=\"spider\"/><origin xyz=\"%g 0 0\"/>"
    "<axis xyz=\"1 0 0\"/></joint>\n"
    "<link name=\"spider\"><inertial><mass value=\"%g\"/><inertia "
    "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" "
    "izz=\"1e-5\"/></inertial></link>\n"
    "<joint name=\"side_l\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"side_gear_l\"/><origin xyz=\"0 -0.04 0\"/>"
    "<axis xyz=\"0 1 0\"/><dynamics damping=\"%g\"/></joint>\n"
    "<link name=\"side_gear_l\"><inertial><mass value=\"1\"/><inertia "
    "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" "
    "izz=\"%g\"/></inertial></link>\n"
    "<joint name=\"side_r\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"side_gear_r\"/><origin xyz=\"0 0.04 0\"/>"
    "<axis xyz=\"0 1 0\"/><dynamics damping=\"%g\"/></joint>\n"
    "<link name=\"side_gear_r\"><inertial><mass value=\"1\"/><inertia "
    "ixx=\"%g\" ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" "
    "izz=\"%g\"/></inertial></link>\n"
    "<sidcar:gear name=\"mesh_l\" joint1=\"spider_pin\" "
    "joint2=\"side_l\" ratio=\"%g\"/>\n"
    "<sidcar:gear name=\"mesh_r\" joint1=\"spider_pin\" "
    "joint2=\"side_r\" ratio=\"%g\"/>\n</robot>\n",
    kJc, kDs, kMs, kJs, cl, jl, jl, jl, cr, jr, jr, jr, kSpider, -kSpider);
  return load(xml);
}

typedef struct DiffRun {
  double wc, wl, wr, ws;  // [rad/s] carrier, sides, spider on the carrier
  double tl, tr;          // [N m] mesh torques on the side gears
  double kin;             // worst |w_l + w_r - 2 w_c| [rad/s]
} DiffRun;

static DiffRun run_diff(scModel *m, double tc, double seconds) {
  DiffRun r = {NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  scSim *s = start(m, 1e-4);
  if (!s) return r;
  int lc = sc_model_link_index(m, "carrier");
  int ll = sc_model_link_index(m, "side_gear_l");
  int lr = sc_model_link_index(m, "side_gear_r");
  int ls = sc_model_link_index(m, "spider");
  const double *tl = probe(s, "mesh_l.torque[N*m]");
  const double *tr = probe(s, "mesh_r.torque[N*m]");
  const double y[3] = {0, 1, 0};
  r.kin = 0.0;
  scError err = {{0}};
  for (long i = 0; i < lround(seconds / 1e-4); ++i) {
    torque(s, lc, y, tc);
    if (!tl || !tr || !sc_sim_step(s, &err)) {
      r.kin = NAN;
      break;
    }
    r.wc = rate(s, lc, y);
    r.wl = rate(s, ll, y);
    r.wr = rate(s, lr, y);
    r.kin = fmax(r.kin, fabs(r.wl + r.wr - 2.0 * r.wc));
  }
  double xs[3]; // the spider's axis turns with the carrier
  sc_quat_rotate(sc_sim_link_pose(s, lc).q, (double[3]){1, 0, 0}, xs);
  double wsa[3], wca[3];
  sc_sim_link_angular_velocity(s, ls, wsa);
  sc_sim_link_angular_velocity(s, lc, wca);
  for (int k = 0; k < 3; ++k) wsa[k] -= wca[k];
  r.ws = dot3(wsa, xs);
  r.tl = tl ? *tl : NAN;
  r.tr = tr ? *tr : NAN;
  sc_sim_destroy(s);
  return r;
}

// 10 N m on the carrier, the left side loaded by 0.5 N m s/rad, the right
// by 1.5: after 1 s (25 time constants J / c) the sides turn at
// T_c / (2 c) each (equal torques T_c / 2), w_l + w_r = 2 w_c throughout,
// and the spider turns at (w_l - w_c) / ratio on the carrier. Tolerance:
// ODE's first-order rotation step of the spider (turning on the turning
// carrier, |w| 8.5 rad/s) errs by about (|w| dt)^2 = 7e-7 a step in
// orientation, which the meshes' and pin's ERP turn into a steady rate
// error of that relative order (measured 1.4e-6, 3.4e-7 at dt / 2).
static void test_open_diff_kinematics(void) {
  const double tc = 10.0, cl = 0.5, cr = 1.5;
  scModel *m = open_diff(0.02, 0.02, cl, cr);
  ENSURE(m);
  DiffRun r = run_diff(m, tc, 1.0);
  printf("  loads %g / %g N m s/rad: w_c %.6f, w_l %.6f (T_c / 2 c_l = "
         "%.6f), w_r %.6f (%.6f) rad/s; worst |w_l + w_r - 2 w_c| %.2g "
         "rad/s; spider %.6f rad/s (%.6f); mesh torques %.6f, %.6f N m\n",
         cl, cr, r.wc, r.wl, tc / (2 * cl), r.wr, tc / (2 * cr), r.kin,
         r.ws, (r.wl - r.wc) / kSpider, r.tl, r.tr);
  const double tol = 1e-5;
  ENSURE(r.kin < tol * r.wc);
  ENSURE_REL(r.wl, tc / (2 * cl), tol);
  ENSURE_REL(r.wr, tc / (2 * cr), tol);
  ENSURE_REL(r.ws, (r.wl - r.wc) / kSpider, tol);
  ENSURE_REL(r.tl, tc / 2, tol);
  ENSURE_REL(r.tr, tc / 2, tol);
  sc_model_free(m);
}

// No loads, unequal side inertias, 1 N m on the carrier: constant
// accelerations from the linear equations (carrier with the spider about
// y, the spider about its pin, the sides; a = spider / side radius)
//   (J_ct + J_l + J_r) a_c + a (J_l - J_r) a_s = T_c
//   a (J_l - J_r) a_c + (J_sx + a^2 (J_l + J_r)) a_s = 0
// and T_l = J_l (a_c + a a_s), T_r = J_r (a_c - a a_s): nearly equal (the
// open differential's equal split) for a light spider.
static void test_open_diff_torque_split(void) {
  const double jrs[2] = {0.01, 0.03};
  for (int k = 0; k < 2; ++k) {
    const double tc = 1.0, jl = 0.01, jr = jrs[k], t = 0.5, a = kSpider;
    scModel *m = open_diff(jl, jr, 0.0, 0.0);
    ENSURE(m);
    DiffRun r = run_diff(m, tc, t);
    double jct = kJc + 1e-5 + kMs * kDs * kDs;
    double m11 = jct + jl + jr, m12 = a * (jl - jr);
    double m22 = kJs + a * a * (jl + jr), det = m11 * m22 - m12 * m12;
    double ac = tc * m22 / det, as = -tc * m12 / det;
    double el = jl * (ac + a * as), er = jr * (ac - a * as);
    printf("  side inertias %g / %g kg m^2: mesh torques %.6f / %.6f N m "
           "(expected %.6f / %.6f; split %.7f); w_l %.4f, w_r %.4f rad/s\n",
           jl, jr, r.tl, r.tr, el, er, r.tl / r.tr, r.wl, r.wr);
    const double tol = 1e-5; // as in test_open_diff_kinematics
    ENSURE_REL(r.tl, el, tol);
    ENSURE_REL(r.tr, er, tol);
    ENSURE(fabs(r.tl / r.tr - 1.0) < (jl == jr ? tol : 0.01));
    ENSURE_REL(r.wl, (ac + a * as) * t, tol);
    ENSURE_REL(r.wr, (ac - a * as) * t, tol);
    ENSURE(r.kin < 1e-5 * r.wc);
    sc_model_free(m);
  }
}

// sc_sim_spin across meshes in a moving housing: the left side gear at 10
// rad/s with the carrier still turns the spider at 10 / ratio on it and
// the right side gear at -10; the first steps keep that.
static void test_spin_through_diff(void) {
  scModel *m = open_diff(0.02, 0.02, 0.0, 0.0);
  ENSURE(m);
  scSim *s = start(m, 1e-4);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "side_l"), 10.0, &err));
  const double x[3] = {1, 0, 0}, y[3] = {0, 1, 0};
  int lc = sc_model_link_index(m, "carrier");
  int ll = sc_model_link_index(m, "side_gear_l");
  int lr = sc_model_link_index(m, "side_gear_r");
  int ls = sc_model_link_index(m, "spider");
  double w0[4] = {rate(s, lc, y), rate(s, ll, y), rate(s, lr, y),
                  rate(s, ls, x)};
  for (int i = 0; i < 10; ++i) ENSURE(sc_sim_step(s, &err));
  printf("  spun: carrier %g, left %g, right %g, spider %g rad/s; after 10 "
         "steps right %.9f\n", w0[0], w0[1], w0[2], w0[3], rate(s, lr, y));
  ENSURE(w0[0] == 0.0 && w0[1] == 10.0);
  ENSURE_NEAR(w0[2], -10.0, 1e-12);
  ENSURE_NEAR(w0[3], 10.0 / kSpider, 1e-12);
  ENSURE_NEAR(rate(s, lr, y), -10.0, 1e-6);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// --- 3. gear selection ------------------------------------------------------

// An input shaft (light) and an output shaft (heavy) 0.1 m apart with a
// 1st (-0.3) and a 2nd gear (-0.6) mesh between them; `extra`: the output's
// centre of mass off its axis by `com_x` [m], hinge damping, more elements.
static const double kR1 = -0.3, kR2 = -0.6, kJin = 0.01, kJout = 1000.0;

static scModel *gearbox_with(double jout, double com_x, double damping,
                             const char *extra) {
  static char xml[4096];
  snprintf(xml, sizeof xml,
    "<robot name=\"box\"><link name=\"world\"/>\n"
    "<joint name=\"input\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"in\"/><axis xyz=\"0 0 1\"/><dynamics damping=\"%g\"/>"
    "</joint>\n"
    "<link name=\"in\"><inertial><mass value=\"1\"/><inertia ixx=\"%g\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n"
    "<joint name=\"output\" type=\"continuous\"><parent link=\"world\"/>"
    "<child link=\"out\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>"
    "<dynamics damping=\"%g\"/></joint>\n"
    "<link name=\"out\"><inertial><origin xyz=\"%g 0 0\"/>"
    "<mass value=\"2\"/><inertia ixx=\"%g\" "
    "ixy=\"0\" ixz=\"0\" iyy=\"%g\" iyz=\"0\" izz=\"%g\"/>"
    "</inertial></link>\n"
    "<sidcar:gear name=\"first\" joint1=\"input\" joint2=\"output\" "
    "ratio=\"%g\" select=\"1\"/>\n"
    "<sidcar:gear name=\"second\" joint1=\"input\" joint2=\"output\" "
    "ratio=\"%g\" select=\"2\"/>\n%s</robot>\n",
    damping, kJin, kJin, kJin, damping, com_x, jout, jout, jout, kR1, kR2,
    extra);
  return load(xml);
}

static scModel *gearbox(void) { return gearbox_with(kJout, 0.0, 0.0, ""); }

// Worst |w_out - ratio w_in| over `steps` steps with torque `t` on the
// input, leaving out the first `skip`.
static double run_gear(scSim *s, int steps, int skip, double t, double ratio) {
  const double z[3] = {0, 0, 1};
  int li = sc_model_link_index(sc_sim_model(s), "in");
  int lo = sc_model_link_index(sc_sim_model(s), "out");
  double worst = 0.0;
  scError err = {{0}};
  for (int i = 0; i < steps; ++i) {
    torque(s, li, z, t);
    if (!sc_sim_step(s, &err)) return INFINITY;
    if (i >= skip)
      worst = fmax(worst, fabs(rate(s, lo, z) - ratio * rate(s, li, z)));
  }
  return worst;
}

// 1st gear at 100 rad/s, neutral (the input runs up alone), then 2nd: the
// mesh engages at zero phase error and ODE's velocity row matches the
// speeds in one step with internal impulses only, so that step keeps
// P = J_in w_in + ratio J_out w_out (the mesh torque on the output is
// -1 / ratio times that on the input): w_in = P / (J_in + ratio^2 J_out),
// almost w_out / ratio with the heavy output. Tolerances:
// - the snap's residual: ODE's constraint force mixing (CFM 1e-10 m/s per
//   N) lets the mesh row and both hinges yield by CFM x force, the force
//   being the snap's impulse J_in dw_in / r_in over one step;
// - running in gear, ODE's rotation step turns a body by w dt - (w
//   dt)^3 / 12 while the mesh row holds the rates exactly: the mesh's ERP
//   keeps the angles with a steady rate offset
//   |w_out| ((w_in dt)^2 - (w_out dt)^2) / 12.
static void test_gear_selection(void) {
  scModel *m = gearbox();
  ENSURE(m);
  const double dt = 1e-4, cfm = 1e-10;
  scSim *s = start(m, dt);
  ENSURE(s);
  const double z[3] = {0, 0, 1};
  int li = sc_model_link_index(m, "in"), lo = sc_model_link_index(m, "out");
  const double *e1 = probe(s, "first.engaged[-]");
  const double *e2 = probe(s, "second.engaged[-]");
  const double *t1 = probe(s, "first.torque[N*m]");
  ENSURE(e1 && e2 && t1 && *e1 == 0.0 && *e2 == 0.0); // starts in neutral
  int gear = sc_sim_input_id(s, "gear");
  sc_sim_set_input(s, gear, 1);
  ENSURE(sc_sim_input_value(s, gear) == 1 && *e1 == 1.0);
  scError err = {{0}};
  ENSURE(sc_sim_spin(s, sc_model_joint_index(m, "input"), 100.0, &err));
  double worst1 = run_gear(s, 1000, 0, 0.0, kR1);
  double w_out = rate(s, lo, z);
  double tol1 = 1.1 * 30 * (pow(100 * dt, 2) - pow(30 * dt, 2)) / 12;
  sc_sim_set_input(s, gear, 0);
  ENSURE(*e1 == 0.0 && *e2 == 0.0);
  run_gear(s, 1000, 0, 0.05, 0.0); // 0.1 s: the input gains 0.5 rad/s
  ENSURE(*t1 == 0.0);
  double wi0 = rate(s, li, z), wo0 = rate(s, lo, z);
  double p0 = kJin * wi0 + kR2 * kJout * wo0;
  double pred = p0 / (kJin + kR2 * kR2 * kJout);
  sc_sim_set_input(s, gear, 2);
  ENSURE(*e1 == 0.0 && *e2 == 1.0);
  double snap = run_gear(s, 1, 0, 0.0, kR2);
  double wi1 = rate(s, li, z), wo1 = rate(s, lo, z);
  double p1 = kJin * wi1 + kR2 * kJout * wo1;
  double r_in = 0.1 * 0.6 / 1.6, r_out = 0.1 / 1.6; // pitch radii [m]
  double force = kJin * fabs(wi1 - wi0) / r_in / dt;
  double tol_snap = 4.0 * cfm * force / r_out; // 3 rows yield
  double worst2 = run_gear(s, 2000, 100, 0.05, kR2);
  double tol2 = 1.1 * 30 * (pow(50 * dt, 2) - pow(30 * dt, 2)) / 12;
  printf("  1st: worst |w_out - r1 w_in| %.2g rad/s (bound %.2g; w_out "
         "%.9f); neutral: w_in %.6f, w_out %.9f; 2nd: after one step w_in "
         "%.6f (w_out / r2 %.6f, P / (J_in + r2^2 J_out) %.6f), |w_out - r2 "
         "w_in| %.2g rad/s (CFM bound %.2g), P %.9f -> %.9f N m s; then "
         "worst %.2g (bound %.2g)\n", worst1, tol1, w_out, wi0, wo0, wi1,
         wo0 / kR2, pred, snap, tol_snap, p0, p1, worst2, tol2);
  ENSURE_REL(w_out, kR1 * 100.0, 1e-6);
  ENSURE(worst1 < tol1 && snap < tol_snap && worst2 < tol2);
  ENSURE_NEAR(wo0, w_out, 1e-12); // neutral: the output coasts
  ENSURE_REL(p1, p0, 1e-12);
  // The residual e = w_out - r2 w_in moves w_in by e / r2 from `pred`.
  ENSURE_NEAR(wi1, pred, snap / fabs(kR2) + 1e-9);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// --- 4. the recorded mesh torque ---------------------------------------------

// 1st gear held by a spring on the output, 0.5 N m on the input: at rest
// the mesh torque on the output about its axis is T_in / r1 (virtual
// work). The output's centre of mass is 0.02 m off its axis, so the
// moment of the mesh force (about 22 N) about the axis, 0.43 N m, must be
// in it: ODE's feedback torque is about the centre of mass.
static void test_recorded_mesh_torque(void) {
  scModel *m = gearbox_with(0.04, 0.02, 0.05, "<sidcar:sid joint=\"output\" "
                            "k=\"100\" loss=\"0\" omega1=\"1\"/>");
  ENSURE(m);
  scSim *s = start(m, 1e-4);
  ENSURE(s);
  const double *t1 = probe(s, "first.torque[N*m]");
  const double *t2 = probe(s, "second.torque[N*m]");
  ENSURE(t1 && t2);
  sc_sim_set_input(s, sc_sim_input_id(s, "gear"), 1);
  run_gear(s, 100000, 0, 0.5, kR1); // 10 s: the hinge damping settles it
  printf("  recorded first.torque %.6f N m for T_in / r1 = %.6f; "
         "second.torque %g\n", *t1, 0.5 / kR1, *t2);
  ENSURE_REL(*t1, 0.5 / kR1, 1e-4); // settled as in gear_test.c
  ENSURE(*t2 == 0.0);
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_moving_housing, filter);
  RUN_TEST(test_no_common_housing, filter);
  RUN_TEST(test_bevel_ratio_and_sign, filter);
  RUN_TEST(test_bevel_refusals, filter);
  RUN_TEST(test_open_diff_kinematics, filter);
  RUN_TEST(test_open_diff_torque_split, filter);
  RUN_TEST(test_spin_through_diff, filter);
  RUN_TEST(test_gear_selection, filter);
  RUN_TEST(test_recorded_mesh_torque, filter);
  TEST_MAIN_END();
}
