// The renderer against the camera model (issue 4, acceptance 1-3):
// - a unit box at a known pose seen by a known camera: inside the box's
//   silhouette, computed here from the pinhole model (8 corners projected,
//   convex hull), the pixels have the box's lit colour; outside it they are
//   background or ground; pixels within 2 px of the silhouette's edge are
//   not judged (anti-aliasing blends them);
// - the same inputs give byte-identical images and PNGs;
// - it runs with DISPLAY unset (CTest unsets it too);
// and the camera modes, the ground slope, the overlay and the arrows.
#include <stdlib.h>

#include "fixtures.h"
#include "render_internal.h"
#include "sidcar/render.h"
#include "test.h"

static const char *g_filter;

// --- the camera model, written out here independently of the renderer --

typedef struct Pinhole {
  double eye[3], s[3], u[3], f[3]; // right, up, forward
  double tan_half, aspect;
  int w, h;
} Pinhole;

static void norm3(double v[3]) {
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i)
    v[i] /= n;
}

static Pinhole pinhole(const double eye[3], const double target[3],
                       double fov_deg, int w, int h) {
  Pinhole c;
  for (int i = 0; i < 3; ++i) {
    c.eye[i] = eye[i];
    c.f[i] = target[i] - eye[i];
  }
  norm3(c.f);
  const double z[3] = {0, 0, 1};
  c.s[0] = c.f[1] * z[2] - c.f[2] * z[1];
  c.s[1] = c.f[2] * z[0] - c.f[0] * z[2];
  c.s[2] = c.f[0] * z[1] - c.f[1] * z[0];
  norm3(c.s);
  c.u[0] = c.s[1] * c.f[2] - c.s[2] * c.f[1];
  c.u[1] = c.s[2] * c.f[0] - c.s[0] * c.f[2];
  c.u[2] = c.s[0] * c.f[1] - c.s[1] * c.f[0];
  c.tan_half = tan(0.5 * fov_deg * M_PI / 180.0);
  c.aspect = (double)w / h;
  c.w = w;
  c.h = h;
  return c;
}

// Pixel coordinates: x right, y down, from the image's top-left corner.
static void project(const Pinhole *c, const double p[3], double out[2]) {
  double d[3] = {p[0] - c->eye[0], p[1] - c->eye[1], p[2] - c->eye[2]};
  double x = d[0] * c->s[0] + d[1] * c->s[1] + d[2] * c->s[2];
  double y = d[0] * c->u[0] + d[1] * c->u[1] + d[2] * c->u[2];
  double z = d[0] * c->f[0] + d[1] * c->f[1] + d[2] * c->f[2];
  out[0] = 0.5 * c->w * (1.0 + x / (z * c->tan_half * c->aspect));
  out[1] = 0.5 * c->h * (1.0 - y / (z * c->tan_half));
}

// Convex hull (Andrew's monotone chain), counter-clockwise in a y-up
// sense; returns the number of hull points written to hull.
static int convex_hull(double pts[][2], int n, double hull[][2]) {
  // sort by x, then y (insertion sort: n is 8)
  for (int i = 1; i < n; ++i)
    for (int j = i;
         j > 0 && (pts[j][0] < pts[j - 1][0] ||
                   (pts[j][0] == pts[j - 1][0] && pts[j][1] < pts[j - 1][1]));
         --j) {
      double t0 = pts[j][0], t1 = pts[j][1];
      pts[j][0] = pts[j - 1][0];
      pts[j][1] = pts[j - 1][1];
      pts[j - 1][0] = t0;
      pts[j - 1][1] = t1;
    }
  int k = 0;
#define CROSS(o, a, b)                                                         \
  (((a)[0] - (o)[0]) * ((b)[1] - (o)[1]) -                                     \
   ((a)[1] - (o)[1]) * ((b)[0] - (o)[0]))
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && CROSS(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k][0] = pts[i][0];
    hull[k][1] = pts[i][1];
    ++k;
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && CROSS(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k][0] = pts[i][0];
    hull[k][1] = pts[i][1];
    ++k;
  }
#undef CROSS
  return k - 1;
}

// Signed distance from q to the convex polygon's boundary: > 0 inside.
static double signed_distance(const double hull[][2], int n,
                              const double q[2]) {
  double best = INFINITY;
  bool inside = true;
  for (int i = 0; i < n; ++i) {
    const double *a = hull[i], *b = hull[(i + 1) % n];
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double cross = ex * (q[1] - a[1]) - ey * (q[0] - a[0]);
    if (cross < 0)
      inside = false;
    double len2 = ex * ex + ey * ey;
    double t = ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double dx = q[0] - (a[0] + t * ex), dy = q[1] - (a[1] + t * ey);
    double d = sqrt(dx * dx + dy * dy);
    if (d < best)
      best = d;
  }
  return inside ? best : -best;
}

// --- colour classes --------------------------------------------------------

// The box is red (0.8, 0.1, 0.1). Lit, a pixel of it is the material
// colour times the light (ambient 0.30 at least, up to 1.3 with the two
// lights) plus a grey specular term: red stays far above green and blue,
// which stay equal.
static bool is_box_colour(const unsigned char *p) {
  int r = p[0], g = p[1], b = p[2];
  int excess = r - (g > b ? g : b);
  bool hue = abs(g - b) <= 6 && excess >= 40;
  bool bright = r >= (int)(0.8 * 0.30 * 255 * 0.9); // ambient floor
  return hue && bright;
}

// Background (0.80, 0.84, 0.88) and the ground's greys (with shadow and
// fog): neutral or bluish, never red.
static bool is_background_or_ground(const unsigned char *p) {
  int r = p[0], g = p[1], b = p[2];
  return r - (g > b ? g : b) <= 6 && b >= r - 8;
}

static scRenderer *render_box(int ss, bool fxaa) {
  scRendererDef def = sc_renderer_default_def();
  def.width = 960;
  def.height = 540;
  def.supersample = ss;
  def.fxaa = fxaa;
  scError err = {{0}};
  scRenderer *r = sc_renderer_create(&def, &err);
  if (!r)
    fprintf(stderr, "%s\n", err.message);
  static Fixture f;
  // A unit box turned 0.5 rad about z and tipped 0.2 rad about x, its
  // lowest corner 0.16 m above the ground (whose shadow falls around it).
  scPose pose = fixture_pose(0.3, -0.2, 0.75, 0.2, 0.0, 0.5);
  fixture_unit_box(&f, pose, 0.8, 0.1, 0.1);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.camera.mode = SC_CAMERA_FIXED;
  const double eye[3] = {3.2, 2.4, 2.1}, target[3] = {0.3, -0.2, 0.6};
  memcpy(s.camera.eye, eye, sizeof eye);
  memcpy(s.camera.target, target, sizeof target);
  s.camera.fov_deg = 45.0;
  s.overlay.show_text = false;
  if (!r || !sc_render_frame(r, &s, &err)) {
    fprintf(stderr, "%s\n", err.message);
    sc_renderer_free(r);
    return NULL;
  }
  return r;
}

static void test_box_silhouette_one(int ss, bool fxaa) {
  scRenderer *r = render_box(ss, fxaa);
  ENSURE(r != NULL);
  int w = sc_renderer_width(r), h = sc_renderer_height(r);
  const unsigned char *px = sc_renderer_pixels(r);
  const double eye[3] = {3.2, 2.4, 2.1}, target[3] = {0.3, -0.2, 0.6};
  Pinhole cam = pinhole(eye, target, 45.0, w, h);
  scPose pose = fixture_pose(0.3, -0.2, 0.75, 0.2, 0.0, 0.5);
  double corners[8][2], hull[9][2];
  for (int k = 0; k < 8; ++k) {
    double local[3] = {k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5,
                       k & 4 ? 0.5 : -0.5};
    double world[3];
    sc_render_pose_apply(&pose, local, world);
    project(&cam, world, corners[k]);
  }
  int n = convex_hull(corners, 8, hull);
  ENSURE(n >= 4);
  long inside = 0, outside = 0, bad_in = 0, bad_out = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double q[2] = {x + 0.5, y + 0.5};
      double d = signed_distance((const double(*)[2])hull, n, q);
      const unsigned char *p = px + ((size_t)y * w + x) * 3;
      if (d > 2.0) {
        ++inside;
        if (!is_box_colour(p)) {
          if (bad_in++ < 3)
            fprintf(stderr, "  inside (%d, %d): %d %d %d\n", x, y, p[0], p[1],
                    p[2]);
        }
      } else if (d < -2.0) {
        ++outside;
        if (!is_background_or_ground(p)) {
          if (bad_out++ < 3)
            fprintf(stderr, "  outside (%d, %d): %d %d %d\n", x, y, p[0], p[1],
                    p[2]);
        }
      }
    }
  }
  printf("  supersample %d fxaa %d: %ld px inside, %ld outside; %ld, %ld "
         "wrong\n",
         ss, fxaa, inside, outside, bad_in, bad_out);
  sc_renderer_free(r);
  ENSURE(inside > 20000); // the box is well in view
  ENSURE(outside > 300000);
  ENSURE(bad_in == 0);
  ENSURE(bad_out == 0);
}

static void test_box_silhouette(void) {
  test_box_silhouette_one(1, true); // the defaults
  if (test_current_failed)
    return;
  test_box_silhouette_one(1, false); // aliased
  if (test_current_failed)
    return;
  test_box_silhouette_one(2, false); // supersampled
}

// sc_render_project and sc_render_view agree with the model above.
static void test_projection_agrees(void) {
  scRendererDef def = sc_renderer_default_def();
  def.width = 320;
  def.height = 200;
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  static Fixture f;
  fixture_unit_box(&f, fixture_pose(0, 0, 0.5, 0, 0, 0), 1, 1, 1);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.camera.mode = SC_CAMERA_FIXED;
  const double eye[3] = {-2, 3, 1.5}, target[3] = {0.1, 0.2, 0.3};
  memcpy(s.camera.eye, eye, sizeof eye);
  memcpy(s.camera.target, target, sizeof target);
  s.camera.fov_deg = 55;
  scRenderView v;
  scError err = {{0}};
  bool ok = sc_render_view(r, &s, &v, &err);
  sc_renderer_free(r);
  ENSURE(ok);
  Pinhole cam = pinhole(eye, target, 55, 320, 200);
  const double pts[3][3] = {{0.5, 0.5, 1}, {-0.5, 0.2, 0}, {0.1, 0.2, 0.3}};
  for (int i = 0; i < 3; ++i) {
    double a[2], b[2];
    ENSURE(sc_render_project(&v, pts[i], a));
    project(&cam, pts[i], b);
    ENSURE_NEAR(a[0], b[0], 1e-9);
    ENSURE_NEAR(a[1], b[1], 1e-9);
  }
  double c[2];
  ENSURE(sc_render_project(&v, target, c));
  ENSURE_NEAR(c[0], 160.0, 1e-9);
  ENSURE_NEAR(c[1], 100.0, 1e-9);
  const double behind[3] = {-4, 5, 2};
  ENSURE(!sc_render_project(&v, behind, c));
}

static const scRendererDef *small_def(int w, int h, int ss) {
  static scRendererDef d;
  d = sc_renderer_default_def();
  d.width = w;
  d.height = h;
  d.supersample = ss;
  return &d;
}

// --- determinism and DISPLAY -----------------------------------------------

static unsigned char *render_car(int ss, bool fxaa, size_t *len) {
  scRendererDef def = sc_renderer_default_def();
  def.supersample = ss;
  def.fxaa = fxaa;
  scRenderer *r = sc_renderer_create(&def, NULL);
  if (!r)
    return NULL;
  static Fixture f;
  fixture_car(&f, 0.4, 0.7);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.overlay.title = "toy_car";
  s.overlay.has_time = true;
  s.overlay.time_s = 1.5;
  s.overlay.has_engine_speed = true;
  s.overlay.engine_speed_rad_s = 90.0;
  scRenderArrow arrow = {{1.7, 0.34, 0.41}, {0, 0, 400}};
  s.overlay.arrow = &arrow;
  s.overlay.narrow = 1;
  unsigned char *png = NULL;
  scPngSettings st = sc_png_default_settings();
  if (sc_render_frame(r, &s, NULL))
    sc_png_encode(sc_renderer_pixels(r), def.width, def.height,
                  (size_t)def.width * 3, &st, &png, len, NULL);
  sc_renderer_free(r);
  return png;
}

// The text panel says what a car run shows (issue 14 item 8): engine and
// vehicle speed and the gear, each only where the overlay has it.
static void test_overlay_lines(void) {
  scRenderScene s = sc_render_scene_default(NULL, NULL);
  scRenderOverlay *o = &s.overlay;
  char lines[SC_RENDER_MAX_LINES][SC_RENDER_LINE];
  o->title = NULL;
  ENSURE(sc_render_overlay_lines(o, lines) == 0);
  o->title = "global_car";
  o->has_time = true;
  o->time_s = 6.0;
  o->has_engine_speed = true;
  o->engine_speed_rad_s = 1587.0 * M_PI / 30.0;
  o->has_vehicle_speed = true;
  o->vehicle_speed_m_s = 11.7 / 3.6;
  o->has_gear = true;
  o->gear = 1;
  scRenderArrow arrow = {{0, 0, 0}, {0, 0, 1}};
  o->arrow = &arrow;
  o->narrow = 1;
  o->arrow_m_per_n = 1e-4;
  int n = sc_render_overlay_lines(o, lines);
  const char *want[] = {"global_car", "t = 6.000 s", "engine 1587 rpm",
                        "speed 11.7 km/h", "gear 1", "arrows: 1 m = 1e+04 N"};
  ENSURE(n == 6);
  for (int i = 0; i < n; ++i) ENSURE(strcmp(lines[i], want[i]) == 0);
  o->gear = 0;
  sc_render_overlay_lines(o, lines);
  ENSURE(strcmp(lines[4], "neutral") == 0);
}

static void test_byte_identical(void) {
  const int cases[3][2] = {{1, 1}, {1, 0}, {2, 0}};
  for (int c = 0; c < 3; ++c) {
    size_t n1 = 0, n2 = 0;
    unsigned char *a = render_car(cases[c][0], cases[c][1], &n1);
    unsigned char *b = render_car(cases[c][0], cases[c][1], &n2);
    bool same = a && b && n1 == n2 && memcmp(a, b, n1) == 0;
    free(a);
    free(b);
    ENSURE(n1 > 10000);
    ENSURE(same);
  }
}

static void test_no_display(void) {
  ENSURE(getenv("DISPLAY") == NULL); // main() unset it; CTest does too
  scRenderer *r = sc_renderer_create(small_def(64, 48, 1), NULL);
  ENSURE(r != NULL);
  scRenderScene s = sc_render_scene_default(NULL, NULL);
  bool ok = sc_render_frame(r, &s, NULL);
  sc_renderer_free(r);
  ENSURE(ok);
}

// --- the camera modes -------------------------------------------------------

static scRenderView view_of(const scRenderScene *s) {
  scRendererDef def = sc_renderer_default_def();
  scRenderer *r = sc_renderer_create(&def, NULL);
  scRenderView v;
  memset(&v, 0, sizeof v);
  if (r)
    sc_render_view(r, s, &v, NULL);
  sc_renderer_free(r);
  return v;
}

// FRAME: every corner of the visuals' bounding box is in the image, and
// the box fills most of it in one direction.
static void test_frame_fits_model(void) {
  static Fixture f;
  fixture_car(&f, 0.0, 0.0);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  for (int az = 0; az < 360; az += 45) {
    s.camera.azimuth_deg = az;
    scRenderView v = view_of(&s);
    scRendererDef def = sc_renderer_default_def();
    scRenderer *r = sc_renderer_create(&def, NULL);
    double lo[3], hi[3];
    bool ok = r && sc_render_bounds(r, &f.model, f.pose, f.model.nlink, lo, hi);
    sc_renderer_free(r);
    ENSURE(ok);
    ENSURE_NEAR(lo[2], 0.0, 1e-6); // tyres touch z = 0
    // All corners in the image, and the farthest out at the renderer's
    // fill fraction (0.85 of the half-size) in x or y: framed tightly.
    double reach = 0.0;
    for (int k = 0; k < 8; ++k) {
      double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
                     k & 4 ? hi[2] : lo[2]},
             q[2];
      ENSURE(sc_render_project(&v, p, q));
      ENSURE(q[0] >= 0 && q[0] <= v.width && q[1] >= 0 && q[1] <= v.height);
      reach = fmax(reach, fabs(q[0] - 0.5 * v.width) / (0.5 * v.width));
      reach = fmax(reach, fabs(q[1] - 0.5 * v.height) / (0.5 * v.height));
    }
    ENSURE_NEAR(reach, 0.85, 0.01);
  }
}

// FOLLOW: moving the link moves eye and target with it; ORBIT: the eye
// turns about the target at the rate.
static void test_follow_and_orbit(void) {
  static Fixture f;
  fixture_car(&f, 0.0, 0.0);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.camera.mode = SC_CAMERA_FOLLOW;
  s.camera.link = 0;
  s.camera.distance_m = 7.0;
  const double offset[3] = {0.1, 0.0, 0.3};
  memcpy(s.camera.target, offset, sizeof offset);
  scRenderView a = view_of(&s);
  ENSURE_NEAR(a.target[0], f.pose[0].p[0] + 0.1, 1e-12);
  ENSURE_NEAR(a.target[2], f.pose[0].p[2] + 0.3, 1e-12);
  double d = 0;
  for (int i = 0; i < 3; ++i)
    d += (a.eye[i] - a.target[i]) * (a.eye[i] - a.target[i]);
  ENSURE_NEAR(sqrt(d), 7.0, 1e-9);
  for (int i = 0; i < f.model.nlink; ++i)
    f.pose[i].p[0] += 12.5;
  scRenderView b = view_of(&s);
  ENSURE_NEAR(b.eye[0] - a.eye[0], 12.5, 1e-9);
  ENSURE_NEAR(b.eye[1] - a.eye[1], 0.0, 1e-9);
  ENSURE_NEAR(b.target[0] - a.target[0], 12.5, 1e-9);

  s.camera.mode = SC_CAMERA_ORBIT;
  s.camera.link = -1;
  s.camera.orbit_rate_deg_s = 30.0;
  s.camera.elevation_deg = 0.0;
  s.overlay.time_s = 0.0;
  scRenderView o0 = view_of(&s);
  s.overlay.time_s = 3.0; // 90 degrees later
  scRenderView o1 = view_of(&s);
  double u[2] = {o0.eye[0] - o0.target[0], o0.eye[1] - o0.target[1]};
  double w[2] = {o1.eye[0] - o1.target[0], o1.eye[1] - o1.target[1]};
  ENSURE_NEAR(u[0] * w[0] + u[1] * w[1], 0.0, 1e-6); // perpendicular
  ENSURE(u[0] * w[1] - u[1] * w[0] > 0.0);           // counter-clockwise
}

// Bad scenes are refused with a message and no crash.
static void test_bad_scene(void) {
  scRenderer *r = sc_renderer_create(small_def(64, 48, 1), NULL);
  ENSURE(r != NULL);
  static Fixture f;
  fixture_unit_box(&f, fixture_pose(0, 0, 0.5, 0, 0, 0), 1, 0, 0);
  scError err = {{0}};
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.nlink = 2;
  bool ok1 = sc_render_frame(r, &s, &err);
  bool msg1 = strstr(err.message, "link poses") != NULL;
  s = sc_render_scene_default(&f.model, f.pose);
  f.pose[0].p[1] = NAN;
  bool ok2 = sc_render_frame(r, &s, &err);
  bool msg2 = strstr(err.message, "'box'") != NULL;
  f.pose[0].p[1] = 0.0;
  s.camera.fov_deg = 0.0;
  bool ok3 = sc_render_frame(r, &s, &err);
  s.camera.fov_deg = 40.0;
  s.camera.mode = SC_CAMERA_FOLLOW;
  s.camera.link = 3;
  bool ok4 = sc_render_frame(r, &s, &err);
  s.camera.mode = SC_CAMERA_FIXED; // eye == target (both zero)
  bool ok5 = sc_render_frame(r, &s, &err);
  sc_renderer_free(r);
  ENSURE(!ok1 && msg1);
  ENSURE(!ok2 && msg2);
  ENSURE(!ok3 && !ok4 && !ok5);
  scError e2 = {{0}};
  ENSURE(!sc_renderer_create(small_def(8, 8, 1), &e2));
  ENSURE(strstr(e2.message, "size") != NULL);
  ENSURE(!sc_renderer_create(small_def(64, 64, 9), &e2));
  ENSURE(strstr(e2.message, "supersample") != NULL);
}

// --- ground slope -----------------------------------------------------------

// Looking along +x at eye height 0.5 m: a point above the eye's height
// ahead is sky on flat ground, ground on a road that climbs at 0.3 rad.
static void test_ground_slope(void) {
  scRendererDef def = sc_renderer_default_def();
  def.width = 320;
  def.height = 240;
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  scRenderScene s = sc_render_scene_default(NULL, NULL);
  s.camera.mode = SC_CAMERA_FIXED;
  const double eye[3] = {-5, 0, 0.5}, target[3] = {0, 0, 0.5};
  memcpy(s.camera.eye, eye, sizeof eye);
  memcpy(s.camera.target, target, sizeof target);
  const double probe[3] = {4.0, 0.0, 4.0 * tan(0.3) - 0.2};
  scRenderView v;
  ENSURE(sc_render_view(r, &s, &v, NULL));
  double q[2];
  ENSURE(sc_render_project(&v, probe, q));
  ENSURE(q[1] < 120.0); // above the horizon
  size_t at = ((size_t)q[1] * def.width + (size_t)q[0]) * 3;
  unsigned char flat[3], sloped[3];
  ENSURE(sc_render_frame(r, &s, NULL));
  memcpy(flat, sc_renderer_pixels(r) + at, 3);
  s.ground.slope_rad = 0.3;
  ENSURE(sc_render_frame(r, &s, NULL));
  memcpy(sloped, sc_renderer_pixels(r) + at, 3);
  sc_renderer_free(r);
  // Background is bluish (b > r by 20), the ground neutral.
  ENSURE(flat[2] - flat[0] > 15);
  ENSURE(sloped[2] - sloped[0] < 10);
}

// --- overlay
// ------------------------------------------------------------------

static void test_font(void) {
  // Every printable glyph has ink (but the space), and no two are alike.
  for (int c = 33; c < 127; ++c) {
    const unsigned char *g = sc_render_font_glyph((unsigned char)c);
    int ink = 0;
    for (int y = 0; y < SC_GLYPH_H; ++y)
      ink += g[y] != 0;
    ENSURE(ink > 0);
    for (int d = 33; d < c; ++d)
      ENSURE(memcmp(g, sc_render_font_glyph((unsigned char)d), SC_GLYPH_H) !=
             0);
  }
  const unsigned char *space = sc_render_font_glyph(' ');
  for (int y = 0; y < SC_GLYPH_H; ++y)
    ENSURE(space[y] == 0);
  // Anything else is the box; a UTF-8 sequence is one character.
  ENSURE(memcmp(sc_render_font_glyph(200), sc_render_font_glyph(127),
                SC_GLYPH_H) == 0);
  ENSURE(sc_render_text_length("t = 1 s") == 7);
  ENSURE(sc_render_text_length("\xe2\x80\x94x") == 2);
}

// The text panel is drawn at the top left, its glyphs in light ink on a
// dark panel; without text nothing is drawn there.
static void test_overlay_text(void) {
  scRendererDef def = sc_renderer_default_def();
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  scRenderScene s = sc_render_scene_default(NULL, NULL);
  s.camera.elevation_deg = 60.0;
  s.overlay.has_time = true;
  s.overlay.time_s = 12.25;
  s.overlay.has_vehicle_speed = true;
  s.overlay.vehicle_speed_m_s = 10.0;
  ENSURE(sc_render_frame(r, &s, NULL));
  const unsigned char *p = sc_renderer_pixels(r);
  // scale 2 at 720 rows: margin 12, padding 8; the first line's glyphs
  // start at (20, 20), each 12 px wide, 18 tall.
  int ink = 0, dark = 0;
  for (int y = 20; y < 38; ++y)
    for (int x = 20; x < 20 + 12 * 11; ++x) {
      const unsigned char *q = p + ((size_t)y * def.width + x) * 3;
      if (q[0] == 242 && q[1] == 242 && q[2] == 242)
        ++ink;
      if (q[0] < 110 && q[1] < 110 && q[2] < 110)
        ++dark;
    }
  // "t = 12.250 s": 't' ink in the first glyph cell.
  bool t_ink = false;
  for (int y = 20; y < 34; ++y)
    for (int x = 20; x < 30; ++x)
      t_ink |= p[((size_t)y * def.width + x) * 3] == 242;
  s.overlay.show_text = false;
  ENSURE(sc_render_frame(r, &s, NULL));
  int ink_off = 0;
  p = sc_renderer_pixels(r);
  for (int y = 20; y < 38; ++y)
    for (int x = 20; x < 20 + 12 * 11; ++x)
      ink_off += p[((size_t)y * def.width + x) * 3] == 242;
  sc_renderer_free(r);
  ENSURE(ink > 150);
  ENSURE(dark > 500);
  ENSURE(t_ink);
  ENSURE(ink_off == 0);
}

// A force arrow appears (orange) over the model where it acts, scaled by
// the force; with the toggle off it is gone.
static void test_arrows(void) {
  scRendererDef def = sc_renderer_default_def();
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  static Fixture f;
  fixture_unit_box(&f, fixture_pose(0, 0, 0.5, 0, 0, 0), 0.2, 0.3, 0.8);
  scRenderScene s = sc_render_scene_default(&f.model, f.pose);
  s.overlay.show_text = false;
  // 500 N up from inside the box, 1 mm/N: 0.5 m long, out of its top.
  scRenderArrow a = {{0, 0, 0.5}, {0, 0, 500}};
  s.overlay.arrow = &a;
  s.overlay.narrow = 1;
  scRenderView v;
  ENSURE(sc_render_view(r, &s, &v, NULL));
  const double mid[3] = {0, 0, 0.75}; // on the shaft, inside the box
  double q[2];
  ENSURE(sc_render_project(&v, mid, q));
  size_t at = ((size_t)q[1] * def.width + (size_t)q[0]) * 3;
  ENSURE(sc_render_frame(r, &s, NULL));
  unsigned char on[3], off[3];
  memcpy(on, sc_renderer_pixels(r) + at, 3);
  s.overlay.show_arrows = false;
  ENSURE(sc_render_frame(r, &s, NULL));
  memcpy(off, sc_renderer_pixels(r) + at, 3);
  sc_renderer_free(r);
  ENSURE(on[0] > on[1] && on[1] > on[2] + 40); // orange
  ENSURE(off[2] > off[0]);                     // the blue box
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  g_filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_overlay_lines, g_filter);
  RUN_TEST(test_box_silhouette, g_filter);
  RUN_TEST(test_projection_agrees, g_filter);
  RUN_TEST(test_byte_identical, g_filter);
  RUN_TEST(test_no_display, g_filter);
  RUN_TEST(test_frame_fits_model, g_filter);
  RUN_TEST(test_follow_and_orbit, g_filter);
  RUN_TEST(test_bad_scene, g_filter);
  RUN_TEST(test_ground_slope, g_filter);
  RUN_TEST(test_font, g_filter);
  RUN_TEST(test_overlay_text, g_filter);
  RUN_TEST(test_arrows, g_filter);
  TEST_MAIN_END();
}
