// vehicles/car_chassis.urdf: the global car's chassis (body, four
// trailing-arm suspensions, wheels with sidcar:tire) on the run's ground
// plane.
// - Flat road: settled, the four tire loads sum to the weight, and the
//   front axle carries the share b / L that the model's centre of mass
//   gives (b its distance to the rear axle, L the wheelbase).
// - 15% climb, all four wheels braked: the normal loads sum to
//   W cos(a), the tire forces along the road to W sin(a), and the rear
//   axle gains W h sin(a) / L (h the COM height over the road), within a
//   tolerance derived from the body's pitch on its springs and its lift
//   on the braked trailing arms.
#include <stdio.h>

#include "sidcar/pose.h"
#include "sidcar/sim.h"
#include "../test.h"

static const char *kCar = SIDCAR_SOURCE_DIR "/vehicles/car_chassis.urdf";
static const double kG = 9.81;
static const char *const kCorner[4] = {"fl", "fr", "rl", "rr"};

static double total_mass(const scModel *m) {
  double mt = 0.0;
  for (int b = 0; b < m->nbody; ++b) mt += m->body[b].mass;
  return mt;
}

// World centre of mass of the whole model from the bodies' masses and COMs
// in their root-link frames, the links posed as in `pose`.
static void model_com(const scModel *m, const scPose *pose, double c[3]) {
  double mt = 0.0;
  c[0] = c[1] = c[2] = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    const scPose *p = &pose[m->body[b].root_link];
    double r[3];
    sc_quat_rotate(p->q, m->body[b].com, r);
    for (int i = 0; i < 3; ++i) c[i] += m->body[b].mass * (p->p[i] + r[i]);
    mt += m->body[b].mass;
  }
  for (int i = 0; i < 3; ++i) c[i] /= mt;
}

// Axle centre (the mean of its two wheel centres) now.
static void axle_centre(const scSim *s, const scModel *m, bool front,
                        double out[3]) {
  out[0] = out[1] = out[2] = 0.0;
  for (int k = front ? 0 : 2; k < (front ? 2 : 4); ++k) {
    char name[32];
    snprintf(name, sizeof name, "wheel_%s", kCorner[k]);
    scPose p = sc_sim_link_pose(s, sc_model_link_index(m, name));
    for (int i = 0; i < 3; ++i) out[i] += 0.5 * p.p[i];
  }
}

typedef struct Loads {
  double fz[4], fx[4];
  double front, rear; // axle normal loads [N]
} Loads;

static bool read_loads(const scSim *s, Loads *l) {
  l->front = l->rear = 0.0;
  for (int k = 0; k < 4; ++k) {
    char name[32];
    snprintf(name, sizeof name, "tire_%s", kCorner[k]);
    const scTireState *st = sc_sim_tire_state(s, sc_sim_tire_index(s, name));
    if (!st) return false;
    l->fz[k] = st->load;
    l->fx[k] = st->fx;
    if (k < 2) l->front += st->load;
    else l->rear += st->load;
  }
  return true;
}

// Slope frame of the road: t along it (uphill, +x rising), n its normal.
static void road_axes(double a, double t[3], double n[3]) {
  t[0] = cos(a), t[1] = 0.0, t[2] = sin(a);
  n[0] = -sin(a), n[1] = 0.0, n[2] = cos(a);
}

static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Geometry of the settled car in the road frame: L (axle to axle along
// the road), b (COM ahead of the rear axle), h (COM over the road).
static void road_geometry(const scSim *s, const scModel *m, double a,
                          double *L, double *b, double *h) {
  scPose *pose = malloc(sizeof *pose * (size_t)m->nlink);
  sc_sim_link_poses(s, pose);
  double c[3], fa[3], ra[3], t[3], n[3];
  model_com(m, pose, c);
  free(pose);
  axle_centre(s, m, true, fa);
  axle_centre(s, m, false, ra);
  road_axes(a, t, n);
  double d[3] = {fa[0] - ra[0], fa[1] - ra[1], fa[2] - ra[2]};
  double e[3] = {c[0] - ra[0], c[1] - ra[1], c[2] - ra[2]};
  *L = dot3(d, t);
  *b = dot3(e, t);
  *h = dot3(c, n); // the road passes through the world origin
}

typedef struct Flat {
  double W, front, rear, L, b, h;
} Flat;

static bool settle_flat(Flat *out) {
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(kCar, NULL, &err);
  if (!m) {
    fprintf(stderr, "%s\n", err.message);
    return false;
  }
  scSimOptions o = sc_sim_default_options();
  o.ground = true;
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) {
    fprintf(stderr, "%s\n", err.message);
    sc_model_free(m);
    return false;
  }
  // The model's centre of mass and axles at the zero configuration.
  scPose *pose = malloc(sizeof *pose * (size_t)m->nlink);
  sc_model_link_poses_zero(m, pose);
  double c0[3], f0[3] = {0}, r0[3] = {0};
  model_com(m, pose, c0);
  for (int k = 0; k < 4; ++k) {
    char name[32];
    snprintf(name, sizeof name, "wheel_%s", kCorner[k]);
    const double *p = pose[sc_model_link_index(m, name)].p;
    for (int i = 0; i < 3; ++i) (k < 2 ? f0 : r0)[i] += 0.5 * p[i];
  }
  free(pose);
  double L0 = f0[0] - r0[0], b0 = c0[0] - r0[0];
  bool ok = sc_sim_settle(s, &err);
  if (!ok) fprintf(stderr, "%s\n", err.message);
  for (int i = 0; ok && i < 2000; ++i) ok = sc_sim_step(s, &err);
  Loads l;
  ok = ok && read_loads(s, &l);
  if (ok) {
    out->W = total_mass(m) * kG;
    out->front = l.front;
    out->rear = l.rear;
    road_geometry(s, m, 0.0, &out->L, &out->b, &out->h);
    printf("  flat: mass %.1f kg, W %.3f N; loads FL %.3f FR %.3f RL %.3f "
           "RR %.3f N, sum %.3f N (%+.4f%%)\n", total_mass(m), out->W,
           l.fz[0], l.fz[1], l.fz[2], l.fz[3], l.front + l.rear,
           100.0 * ((l.front + l.rear) / out->W - 1.0));
    printf("  flat: zero config L %.4f m, b %.4f m, b/L %.5f, COM z %.4f m;"
           " settled L %.4f b %.4f h %.4f m, b/L %.5f\n", L0, b0, b0 / L0,
           c0[2], out->L, out->b, out->h, out->b / out->L);
    printf("  flat: front share %.5f (%+.4f%% vs the model's b/L)\n",
           l.front / (l.front + l.rear),
           100.0 * (l.front / (l.front + l.rear) / (b0 / L0) - 1.0));
    // The brief's check is against the model's zero-configuration COM.
    ok = fabs(l.front / (l.front + l.rear) / (b0 / L0) - 1.0) <= 0.005;
    if (!ok) fprintf(stderr, "  front share off the model's b/L by > 0.5%%\n");
  }
  sc_sim_destroy(s);
  sc_model_free(m);
  return ok;
}

static void test_flat_static_loads(void) {
  Flat f;
  ENSURE(settle_flat(&f));
  ENSURE_REL(f.front + f.rear, f.W, 0.005);
  ENSURE_REL(f.front / (f.front + f.rear), f.b / f.L, 0.005);
}

// The car placed on the road of slope a (a world link and a floating
// joint give the free body its initial pose), every hub braked.
static scModel *load_on_slope(double a, double brake) {
  FILE *fp = fopen(kCar, "rb");
  if (!fp) return NULL;
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  fclose(fp);
  buf[n] = 0;
  const char *tag = "xmlns:sidcar=\"https://sidcar.dev/urdf\">";
  char *at = strstr(buf, tag);
  if (!at) return NULL;
  at += strlen(tag);
  static char xml[sizeof buf + 1024];
  int head = (int)(at - buf);
  snprintf(xml, sizeof xml,
           "%.*s\n  <link name=\"world\"/>\n  <joint name=\"place\" "
           "type=\"floating\"><parent link=\"world\"/><child link=\"body\"/>"
           "<origin xyz=\"0 0 0\" rpy=\"0 %.17g 0\"/></joint>%s",
           head, buf, -a, at);
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(xml, strlen(xml), kCar, NULL, NULL,
                                         &err);
  if (!m) {
    fprintf(stderr, "%s\n", err.message);
    return NULL;
  }
  // The brakes: ODE's hinge motor holding the hub (<dynamics friction>).
  for (int k = 0; k < 4; ++k) {
    char name[32];
    snprintf(name, sizeof name, "hub_%s", kCorner[k]);
    m->joint[sc_model_joint_index(m, name)].friction = brake;
  }
  return m;
}

static void test_braked_on_15_percent_climb(void) {
  Flat f;
  ENSURE(settle_flat(&f));
  const double a = atan(0.15);
  scModel *m = load_on_slope(a, 3000.0);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  o.ground = true;
  o.slope_rad = a;
  scError err = {{0}};
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  bool ok = sc_sim_settle(s, &err);
  if (!ok) fprintf(stderr, "%s\n", err.message);
  ENSURE(ok);
  for (int i = 0; i < 2000; ++i) ENSURE(sc_sim_step(s, &err));
  Loads l;
  ENSURE(read_loads(s, &l));
  double W = total_mass(m) * kG;
  double fx = l.fx[0] + l.fx[1] + l.fx[2] + l.fx[3];
  double L, b, h;
  road_geometry(s, m, a, &L, &b, &h);
  // Exact statics of the settled car: moments about the rear contact
  // line (the tire forces along the road act on it).
  double rear_exact = W * ((L - b) * cos(a) + h * sin(a)) / L;
  // The textbook transfer from the flat car's geometry.
  double transfer = l.rear - f.rear * cos(a);
  double want = W * f.h * sin(a) / f.L;
  // Tolerance, from how the car deforms between the flat and the slope:
  // - pitch: the transfer dT loads the rear springs and tires by dT / 2
  //   each and unloads the front ones, pitching the body by
  //   theta = dT / 2 (1/k_f + 1/k_r + 2/k_z) / L (k the wheel rates:
  //   the arm's k_theta / l^2) about the wheel centres (the tires hold
  //   them along the road); the body's COM, hb - r over them, moves back
  //   by (hb - r) theta: W (m_b / m) (hb - r) theta / L more on the rear;
  // - heave: the brakes hand each tire's Fx rho to its trailing arm, which
  //   opens by Fx rho / k_theta and lifts the body by l Fx rho / k_theta:
  //   the COM rises by (m_b / m) of that, W dh sin(a) / L more on the rear.
  // Twice their sum, plus 0.1% of the axle load for the settling.
  int jf = sc_model_joint_index(m, "susp_fl");
  int jr = sc_model_joint_index(m, "susp_rl");
  double arm = fabs(m->joint[sc_model_joint_index(m, "hub_fl")].origin.p[0]);
  double ktf = m->sid[m->joint[jf].sid].params.curve.k;
  double ktr = m->sid[m->joint[jr].sid].params.curve.k;
  double kf = ktf / (arm * arm), kr = ktr / (arm * arm);
  double kz = m->tire[0].params.kz, r = m->tire[0].params.radius;
  double theta = 0.5 * want * (1 / kf + 1 / kr + 2 / kz) / f.L;
  int bl = sc_model_link_index(m, "body");
  const scBody *bb = &m->body[m->link[bl].body];
  double hb = bb->com[2]; // over the body frame, which starts on the road
  double share = bb->mass / total_mass(m);
  double shift = W * share * (hb - r) * theta / f.L;
  double lift = share * arm * (W * sin(a) / 4) * r * 0.5 * (1 / ktf + 1 / ktr);
  double heave = W * lift * sin(a) / f.L;
  double tol = 2.0 * (shift + heave) + 1e-3 * f.rear;
  printf("  slope %.2f%%: loads FL %.3f FR %.3f RL %.3f RR %.3f N; normal "
         "sum %.3f N, W cos(a) %.3f (%+.4f%%); Fx sum %.3f N, W sin(a) "
         "%.3f (%+.4f%%)\n", 100 * tan(a), l.fz[0], l.fz[1], l.fz[2],
         l.fz[3], l.front + l.rear, W * cos(a),
         100 * ((l.front + l.rear) / (W * cos(a)) - 1), fx, W * sin(a),
         100 * (fx / (W * sin(a)) - 1));
  printf("  slope: settled L %.4f b %.4f h %.4f m; rear %.3f N, exact "
         "statics %.3f (%+.4f%%)\n", L, b, h, l.rear, rear_exact,
         100 * (l.rear / rear_exact - 1));
  printf("  slope: transfer to the rear %.3f N, W h sin(a) / L %.3f N "
         "(%+.3f%%); pitch estimate %.3g rad -> %.2f N, lift %.4f m -> %.2f "
         "N; tolerance %.2f N\n", transfer, want,
         100 * (transfer / want - 1), theta, shift, lift, heave, tol);
  ENSURE_REL(l.front + l.rear, W * cos(a), 0.005);
  ENSURE_REL(fx, W * sin(a), 0.005);
  ENSURE_REL(l.rear, rear_exact, 0.002);
  ENSURE_NEAR(transfer, want, tol);
  ENSURE(transfer > 0.0);
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_flat_static_loads, filter);
  RUN_TEST(test_braked_on_15_percent_climb, filter);
  TEST_MAIN_END();
}
