// Real ROS robots with Collada meshes, read through assimp (docs/render.md):
// the Kobuki of shared/urdf-dae/ and the urdf_tutorial's R2D2 with its PR2
// gripper fingers (tests/render/data/urdf_tutorial/). The meshes' sizes
// and silhouettes are checked against what the URDFs say independently of
// the mesh files: the Kobuki's collision cylinders (the body's, the
// wheels'), the gripper's joint offsets. A mesh skipped, or read at another
// unit (a factor of 0.01, 0.0254, 1000) or turned by the file's up axis,
// fails.
//   render_dae_test KOBUKI_PACKAGE_DIR DATA_DIR [filter]
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sidcar/model.h"
#include "sidcar/render.h"
#include "test.h"

static const char *g_kobuki_dir, *g_data_dir;

typedef struct Warnings {
  int count;
} Warnings;

static void on_warning(void *user, const char *msg) {
  ((Warnings *)user)->count++;
  fprintf(stderr, "warning: %s\n", msg);
}

static scModel *load(const char *urdf, const char *packages) {
  scLoadOptions opt = {packages};
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(urdf, &opt, &err);
  if (!m)
    fprintf(stderr, "%s\n", err.message);
  return m;
}

// The visuals (or collision shapes) of the links named in `links` (NULL:
// all), as a model to draw: a shallow copy of m with its own array.
typedef struct Subset {
  scModel model;
  scGeom geom[64];
} Subset;

static void subset(const scModel *m, bool collision, const char *const *links,
                   Subset *out) {
  out->model = *m;
  out->model.nvisual = 0;
  out->model.visual = out->geom;
  int n = collision ? m->ncollision : m->nvisual;
  const scGeom *all = collision ? m->collision : m->visual;
  for (int i = 0; i < n && out->model.nvisual < 64; ++i) {
    bool keep = links == NULL;
    for (int k = 0; links && links[k]; ++k)
      keep |= strcmp(m->link[all[i].link].name, links[k]) == 0;
    if (keep)
      out->geom[out->model.nvisual++] = all[i];
  }
}

typedef struct Silhouette {
  long area;        // pixels not the background's
  int x0, y0, x1, y1; // their bounding box [px], x1, y1 exclusive
} Silhouette;

enum { kW = 480, kH = 360 };

// The model's silhouette from a fixed camera, over no ground, no shadow,
// no anti-aliasing: every pixel the model covers differs from the flat
// background (the image's corner, which the model leaves free).
static Silhouette silhouette(scRenderer *r, const scModel *m, const scPose *pose,
                             const double eye[3], const double target[3],
                             double fov_deg) {
  scRenderScene s = sc_render_scene_default(m, pose);
  s.camera.mode = SC_CAMERA_FIXED;
  s.camera.fov_deg = fov_deg;
  memcpy(s.camera.eye, eye, 3 * sizeof *eye);
  memcpy(s.camera.target, target, 3 * sizeof *target);
  s.ground.show = false;
  s.ground.shadow = false;
  s.overlay.show_text = false;
  Silhouette out = {0, kW, kH, 0, 0};
  scError err = {{0}};
  if (!sc_render_frame(r, &s, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return out;
  }
  const unsigned char *p = sc_renderer_pixels(r);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const unsigned char *q = p + 3 * ((size_t)y * kW + x);
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2])
        continue;
      out.area++;
      out.x0 = x < out.x0 ? x : out.x0;
      out.y0 = y < out.y0 ? y : out.y0;
      out.x1 = x + 1 > out.x1 ? x + 1 : out.x1;
      out.y1 = y + 1 > out.y1 ? y + 1 : out.y1;
    }
  return out;
}

static scRenderer *renderer(Warnings *w) {
  scRendererDef def = sc_renderer_default_def();
  def.width = kW;
  def.height = kH;
  def.fxaa = false;
  def.warn = on_warning;
  def.warn_user = w;
  return sc_renderer_create(&def, NULL);
}

// The Kobuki: body, board and wheels are drawn, at the size and place its
// collision cylinders give.
static void test_kobuki(void) {
  char urdf[1024];
  snprintf(urdf, sizeof urdf,
           "%s/micro-ros_kobuki_demo_robot-description/urdf/kobuki.urdf",
           g_kobuki_dir);
  scModel *m = load(urdf, g_kobuki_dir);
  ENSURE(m != NULL);
  if (!m)
    return;
  scPose *pose = malloc((size_t)m->nlink * sizeof *pose);
  ENSURE(pose != NULL);
  sc_model_link_poses_zero(m, pose);
  Warnings warn = {0};
  scRenderer *r = renderer(&warn);
  ENSURE(r != NULL);

  // All four mesh visuals (body, board, two wheels) are read and drawn.
  scRenderScene s = sc_render_scene_default(m, pose);
  ENSURE(m->nvisual == 4);
  ENSURE(sc_render_frame(r, &s, NULL));
  ENSURE(sc_renderer_drawn(r) == 4);
  ENSURE(warn.count == 0);

  // Size: the visuals span the body's collision cylinder (radius 0.178 m,
  // 0.10938 m long at z = 0.0102 + 0.05949 m). The body mesh is the
  // bumper's 0.352 m (Yujin's 351.5 mm), inside the cylinder by 2 mm of
  // radius: 2 % of the diameter. Its top is the cylinder's within 1 mm;
  // its bottom, and the wheels', is the ground (base_footprint, z = 0).
  double lo[3], hi[3];
  ENSURE(sc_render_bounds(r, m, pose, m->nlink, lo, hi));
  double collision_d = 2 * 0.178;
  ENSURE_REL(hi[0] - lo[0], collision_d, 0.02);
  ENSURE_REL(hi[1] - lo[1], collision_d, 0.02);
  ENSURE_NEAR(hi[2], 0.0102 + 0.05949 + 0.5 * 0.10938, 0.002);
  ENSURE_NEAR(lo[2], 0.0, 0.002);

  // The silhouette from above, from 10 m with a 2.6 deg field (nearly
  // parallel: the body's 0.12 m of height change its scale by 1.2 %): the
  // body's outline against its collision cylinder's disc. The areas go as
  // the squared radii, (0.176/0.178)^2 = 0.98, less where the bumper's
  // outline is not round: 0.90 to 1.0; the extents as the radii, within
  // 2 % (radius) + 1.2 % (depth) and 2 px of edge rounding.
  const double above[3] = {0.0, -0.01, 10.0}, centre[3] = {0.0, 0.0, 0.06};
  const double narrow = 2.6;
  Subset vis, col;
  static const char *const body[] = {"base_link", NULL};
  subset(m, false, body, &vis);
  subset(m, true, body, &col);
  Silhouette sv = silhouette(r, &vis.model, pose, above, centre, narrow);
  Silhouette sc = silhouette(r, &col.model, pose, above, centre, narrow);
  fprintf(stderr, "kobuki body from above: %ld px (collision cylinder %ld), "
                  "%d x %d px (%d x %d)\n",
          sv.area, sc.area, sv.x1 - sv.x0, sv.y1 - sv.y0, sc.x1 - sc.x0,
          sc.y1 - sc.y0);
  ENSURE(sc.area > 20000);
  ENSURE(sv.area >= 0.90 * sc.area && sv.area <= 1.0 * sc.area);
  ENSURE_NEAR(sv.x1 - sv.x0, sc.x1 - sc.x0, 0.032 * (sc.x1 - sc.x0) + 2);
  ENSURE_NEAR(sv.y1 - sv.y0, sc.y1 - sc.y0, 0.032 * (sc.y1 - sc.y0) + 2);
  ENSURE_NEAR(0.5 * (sv.x0 + sv.x1), 0.5 * (sc.x0 + sc.x1), 2);

  // Each wheel seen along its axle (from the side, y) against its
  // collision cylinder (radius 0.0352 m, the mesh's 0.0349 to 0.0352):
  // areas within 3 %, extents within 2 px.
  static const char *const wheels[2][2] = {{"wheel_left_link", NULL},
                                           {"wheel_right_link", NULL}};
  for (int k = 0; k < 2; ++k) {
    double y = k == 0 ? 0.115 : -0.115;
    const double side[3] = {0.0, 40.0 * y, 0.0352},
                 hub[3] = {0.0, y, 0.0352};
    subset(m, false, wheels[k], &vis);
    subset(m, true, wheels[k], &col);
    Silhouette wv = silhouette(r, &vis.model, pose, side, hub, 1.6);
    Silhouette wc = silhouette(r, &col.model, pose, side, hub, 1.6);
    fprintf(stderr, "%s from the side: %ld px (collision %ld)\n", wheels[k][0],
            wv.area, wc.area);
    ENSURE(wc.area > 5000);
    ENSURE_REL((double)wv.area, (double)wc.area, 0.03);
    ENSURE_NEAR(wv.x1 - wv.x0, wc.x1 - wc.x0, 2);
    ENSURE_NEAR(wv.y1 - wv.y0, wc.y1 - wc.y0, 2);
  }

  // The board (no collision shape): 0.158 x 0.100 m and 2 mm thick,
  // lying flat on the body: seen from above it covers more than ten times
  // what it covers seen edge-on from the front. Turned by its file's
  // Z_UP (as assimp does by default) it stands on edge: the reverse.
  static const char *const board[] = {"olimex_board", NULL};
  subset(m, false, board, &vis);
  const double board_at[3] = {0.021, 0.0, 0.103};
  const double top[3] = {0.021, -0.001, 0.6}, front[3] = {0.6, 0.0, 0.103};
  Silhouette bt = silhouette(r, &vis.model, pose, top, board_at, 40.0);
  Silhouette bf = silhouette(r, &vis.model, pose, front, board_at, 40.0);
  fprintf(stderr, "board from above %ld px, edge-on %ld px\n", bt.area,
          bf.area);
  ENSURE(bt.area > 10000);
  ENSURE(bt.area > 10 * bf.area);

  ENSURE(warn.count == 0);
  sc_renderer_free(r);
  free(pose);
  sc_model_free(m);
}

// The R2D2 of ROS's urdf_tutorial (07-physics.urdf): its four gripper
// meshes (PR2 fingers, Collada, PNG textures) are drawn where the URDF
// puts them: each finger reaches its tip (whose visual the URDF puts
// 0.09137 m out along the finger) and the tips go on beyond it.
static void test_r2d2_gripper(void) {
  char urdf[1024], packages[1024];
  snprintf(urdf, sizeof urdf, "%s/urdf_tutorial/urdf/07-physics.urdf",
           g_data_dir);
  snprintf(packages, sizeof packages, "%s", g_data_dir);
  scModel *m = load(urdf, packages);
  ENSURE(m != NULL);
  if (!m)
    return;
  scPose *pose = malloc((size_t)m->nlink * sizeof *pose);
  ENSURE(pose != NULL);
  sc_model_link_poses_zero(m, pose);
  Warnings warn = {0};
  scRenderer *r = renderer(&warn);
  ENSURE(r != NULL);
  scRenderScene s = sc_render_scene_default(m, pose);
  ENSURE(sc_render_frame(r, &s, NULL));
  ENSURE(sc_renderer_drawn(r) == m->nvisual);
  ENSURE(warn.count == 0);

  // The gripper's frames: the fingers' links (at the pole's end, x = 0.19
  // + 0.2 m) and the tips' visual origins, 0.09137 m further out along
  // +x (the tips' links are the fingers' frames).
  int lg = sc_model_link_index(m, "left_gripper");
  int lt = sc_model_link_index(m, "left_tip");
  ENSURE(lg >= 0 && lt >= 0);
  if (lg < 0 || lt < 0)
    return;
  ENSURE_NEAR(pose[lg].p[0], 0.39, 1e-9);
  ENSURE(m->link[lt].visual_count == 1);
  double tip_x = pose[lt].p[0] + m->visual[m->link[lt].visual_first].origin.p[0];
  ENSURE_NEAR(tip_x - pose[lg].p[0], 0.09137, 1e-9);
  static const char *const finger[] = {"left_gripper", "right_gripper", NULL};
  static const char *const tips[] = {"left_tip", "right_tip", NULL};
  Subset sub;
  double lo[3], hi[3];
  subset(m, false, finger, &sub);
  ENSURE(sub.model.nvisual == 2);
  ENSURE(sc_render_bounds(r, &sub.model, pose, m->nlink, lo, hi));
  fprintf(stderr, "fingers: x %.4f..%.4f m (their joint %.4f, the tips' %.4f)\n",
          lo[0], hi[0], pose[lg].p[0], tip_x);
  // A finger starts at its joint (within 1 cm: the hinge's knuckle) and
  // ends at its tip's joint (within 1 cm: the tip's hinge).
  ENSURE_NEAR(lo[0], pose[lg].p[0], 0.01);
  ENSURE_NEAR(hi[0], tip_x, 0.01);
  subset(m, false, tips, &sub);
  ENSURE(sc_render_bounds(r, &sub.model, pose, m->nlink, lo, hi));
  fprintf(stderr, "tips: x %.4f..%.4f m\n", lo[0], hi[0]);
  // The tips: from before their joint to a few cm beyond it (a PR2
  // fingertip is 2 to 4 cm long).
  ENSURE(lo[0] < tip_x && hi[0] > tip_x + 0.02 && hi[0] < tip_x + 0.04);

  // Seen from the front-left, the gripper's pixels are all inside the
  // projection of its bounding box (the fingers drawn where they are) and
  // fill a good part of it.
  static const char *const grip[] = {"left_gripper", "right_gripper",
                                     "left_tip", "right_tip", NULL};
  subset(m, false, grip, &sub);
  ENSURE(sc_render_bounds(r, &sub.model, pose, m->nlink, lo, hi));
  double target[3], eye[3];
  for (int i = 0; i < 3; ++i)
    target[i] = 0.5 * (lo[i] + hi[i]);
  eye[0] = target[0] + 0.25;
  eye[1] = target[1] + 0.15;
  eye[2] = target[2] + 0.1;
  Silhouette g = silhouette(r, &sub.model, pose, eye, target, 40.0);
  scRenderScene view = sc_render_scene_default(&sub.model, pose);
  view.camera.mode = SC_CAMERA_FIXED;
  view.camera.fov_deg = 40.0;
  memcpy(view.camera.eye, eye, sizeof eye);
  memcpy(view.camera.target, target, sizeof target);
  scRenderView v;
  ENSURE(sc_render_view(r, &view, &v, NULL));
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    double p[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1],
                   c & 4 ? hi[2] : lo[2]},
           q[2];
    ENSURE(sc_render_project(&v, p, q));
    x0 = fmin(x0, q[0]);
    y0 = fmin(y0, q[1]);
    x1 = fmax(x1, q[0]);
    y1 = fmax(y1, q[1]);
  }
  fprintf(stderr, "gripper: %ld px in %d..%d x %d..%d (its box %.0f..%.0f x "
                  "%.0f..%.0f)\n",
          g.area, g.x0, g.x1, g.y0, g.y1, x0, x1, y0, y1);
  ENSURE(g.area > 0.15 * (x1 - x0) * (y1 - y0));
  ENSURE(g.x0 >= x0 - 1 && g.x1 <= x1 + 1 && g.y0 >= y0 - 1 && g.y1 <= y1 + 1);
  ENSURE(warn.count == 0);
  sc_renderer_free(r);
  free(pose);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  if (argc < 3) {
    fprintf(stderr, "usage: render_dae_test KOBUKI_DIR DATA_DIR [filter]\n");
    return 2;
  }
  g_kobuki_dir = argv[1];
  g_data_dir = argv[2];
  const char *filter = argc > 3 ? argv[3] : NULL;
  RUN_TEST(test_kobuki, filter);
  RUN_TEST(test_r2d2_gripper, filter);
  TEST_MAIN_END();
}
