// Mesh visuals: the warnings for missing or unreadable meshes, and that a
// mesh cube draws where a box primitive does (the mesh reader itself:
// tests/io/mesh_file_test.c).
#include <stdlib.h>
#include <unistd.h>

#include "fixtures.h"
#include "mesh_cube.h"
#include "sidcar/render.h"
#include "test.h"

typedef struct Warnings {
  int count;
  char last[512];
} Warnings;

static void on_warning(void *user, const char *msg) {
  Warnings *w = user;
  w->count++;
  snprintf(w->last, sizeof w->last, "%s", msg);
}

static char g_dir[64];

static void write_file(const char *path, const void *data, size_t len) {
  FILE *fp = fopen(path, "wb");
  if (!fp)
    return;
  fwrite(data, 1, len, fp);
  fclose(fp);
}

static long red_pixels(const unsigned char *p, int w, int h) {
  long n = 0;
  for (long i = 0; i < (long)w * h; ++i)
    n += p[3 * i] > p[3 * i + 1] + 40 && p[3 * i] > p[3 * i + 2] + 40;
  return n;
}

// The cube as an STL mesh visual (scaled by 2 x 1 x 0.5) covers the same
// pixels as a box primitive of that size; a missing and an unreadable
// mesh are skipped with one warning each, however many frames.
static void test_mesh_visuals(void) {
  char stl[128], dae[128];
  snprintf(stl, sizeof stl, "%s/cube.stl", g_dir);
  snprintf(dae, sizeof dae, "%s/part.dae", g_dir);
  size_t len;
  unsigned char *d = binary_stl("cube", &len);
  ENSURE(d != NULL);
  write_file(stl, d, len);
  free(d);
  write_file(dae, "<COLLADA/>", 10);

  Warnings warn = {0, ""};
  scRendererDef def = sc_renderer_default_def();
  def.width = 400;
  def.height = 300;
  def.warn = on_warning;
  def.warn_user = &warn;
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  static Fixture f;
  scRenderScene s;
  scPose at = fixture_pose(0, 0, 0.5, 0, 0, 0.4);
  unsigned char *images[2];
  for (int k = 0; k < 2; ++k) {
    fixture_init(&f, "m");
    int l = fixture_link(&f, "base", at);
    scGeom *g = fixture_visual(&f, l, k ? SC_GEOM_MESH : SC_GEOM_BOX, 2, 1, 0.5,
                               fixture_identity(), 0.8, 0.1, 0.1);
    if (k)
      g->mesh_path = stl;
    s = sc_render_scene_default(&f.model, f.pose);
    s.camera.mode = SC_CAMERA_FIXED;
    const double eye[3] = {3, 2.5, 2}, target[3] = {0, 0, 0.5};
    memcpy(s.camera.eye, eye, sizeof eye);
    memcpy(s.camera.target, target, sizeof target);
    s.overlay.show_text = false;
    s.ground.shadow = false;
    ENSURE(sc_render_frame(r, &s, NULL));
    images[k] = malloc((size_t)def.width * def.height * 3);
    ENSURE(images[k] != NULL);
    memcpy(images[k], sc_renderer_pixels(r),
           (size_t)def.width * def.height * 3);
  }
  long a = red_pixels(images[0], def.width, def.height);
  long b = red_pixels(images[1], def.width, def.height);
  long differ = 0;
  for (long i = 0; i < (long)def.width * def.height; ++i) {
    bool ra = images[0][3 * i] > images[0][3 * i + 1] + 40;
    bool rb = images[1][3 * i] > images[1][3 * i + 1] + 40;
    differ += ra != rb;
  }
  free(images[0]);
  free(images[1]);
  ENSURE(a > 5000);
  ENSURE(labs(a - b) < a / 100);
  ENSURE(differ < a / 50);
  ENSURE(warn.count == 0);

  // Missing (the loader found no file) and unreadable meshes.
  fixture_init(&f, "m");
  int l = fixture_link(&f, "base", at);
  scGeom *g1 =
      fixture_visual(&f, l, SC_GEOM_MESH, 1, 1, 1, fixture_identity(), 1, 1, 1);
  g1->mesh_uri = "package://gone/meshes/body.stl";
  scGeom *g2 =
      fixture_visual(&f, l, SC_GEOM_MESH, 1, 1, 1, fixture_identity(), 1, 1, 1);
  g2->mesh_uri = "part.dae";
  g2->mesh_path = dae;
  fixture_visual(&f, l, SC_GEOM_SPHERE, 0.3, 0, 0, fixture_identity(), 1, 0, 0);
  s = sc_render_scene_default(&f.model, f.pose);
  for (int frame = 0; frame < 3; ++frame)
    ENSURE(sc_render_frame(r, &s, NULL));
  sc_renderer_free(r);
  ENSURE(warn.count == 2);
  ENSURE(strstr(warn.last, "'.dae' is not supported") != NULL);
  ENSURE(strstr(warn.last, "link 'base'") != NULL);
  unlink(stl);
  unlink(dae);
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  const char *filter = argc > 1 ? argv[1] : NULL;
  snprintf(g_dir, sizeof g_dir, "/tmp/sidcar-mesh-XXXXXX");
  if (!mkdtemp(g_dir)) {
    perror("mkdtemp");
    return 1;
  }
  RUN_TEST(test_mesh_visuals, filter);
  rmdir(g_dir);
  TEST_MAIN_END();
}
