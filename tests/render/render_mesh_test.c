// Mesh files (STL binary and ASCII, OBJ) and mesh visuals: what the
// loaders read, the messages for bad files, the warnings for missing or
// unreadable meshes, and that a mesh cube draws where a box primitive does.
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include "fixtures.h"
#include "render_internal.h"
#include "sidcar/render.h"
#include "test.h"

// The 12 triangles of a unit cube centred at the origin, outward winding.
static int cube_triangles(float tri[12][9]) {
  scTriMesh m;
  if (!sc_render_shape_box(&m))
    return 0;
  for (size_t t = 0; t < m.ntri; ++t)
    for (int v = 0; v < 3; ++v)
      for (int i = 0; i < 3; ++i)
        tri[t][v * 3 + i] = m.vn[t * 18 + v * 6 + i];
  int n = (int)m.ntri;
  sc_mesh_free(&m);
  return n;
}

static void put32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)v;
  p[1] = (unsigned char)(v >> 8);
  p[2] = (unsigned char)(v >> 16);
  p[3] = (unsigned char)(v >> 24);
}

// A binary STL of the cube; `header` starts the 80-byte header (binary
// files that begin with "solid" exist and must still read as binary).
static unsigned char *binary_stl(const char *header, size_t *len) {
  float tri[12][9];
  int n = cube_triangles(tri);
  *len = 84 + 50 * (size_t)n;
  unsigned char *d = calloc(1, *len);
  if (!d)
    return NULL;
  memcpy(d, header, strlen(header));
  put32(d + 80, (uint32_t)n);
  for (int t = 0; t < n; ++t) {
    unsigned char *rec = d + 84 + 50 * t;
    // the file's normal is left zero, as many exporters do
    for (int i = 0; i < 9; ++i) {
      uint32_t u;
      memcpy(&u, &tri[t][i], 4);
      put32(rec + 12 + 4 * i, u);
    }
  }
  return d;
}

static void ensure_cube(const scTriMesh *m) {
  ENSURE(m->ntri == 12);
  for (int i = 0; i < 3; ++i) {
    ENSURE_NEAR(m->lo[i], -0.5, 1e-7);
    ENSURE_NEAR(m->hi[i], 0.5, 1e-7);
  }
  // Cube edges are 90 degrees, beyond the crease angle: every vertex
  // normal is its face's, an axis, pointing out.
  for (size_t v = 0; v < 36; ++v) {
    const float *p = m->vn + v * 6, *n = p + 3;
    int axis = fabsf(n[0]) > 0.99f ? 0 : fabsf(n[1]) > 0.99f ? 1 : 2;
    ENSURE(fabsf(n[axis]) > 0.999f);
    ENSURE(n[axis] * p[axis] > 0.0f);
  }
}

static void test_stl_binary(void) {
  size_t len;
  unsigned char *d = binary_stl("binary cube", &len);
  ENSURE(d != NULL);
  scTriMesh m;
  scError err = {{0}};
  bool ok = sc_mesh_load_memory("cube.stl", d, len, &m, &err);
  if (!ok)
    fprintf(stderr, "%s\n", err.message);
  free(d);
  ENSURE(ok);
  ensure_cube(&m);
  sc_mesh_free(&m);
  // A header that starts with "solid": the size decides.
  d = binary_stl("solid but binary", &len);
  ENSURE(d != NULL);
  ok = sc_mesh_load_memory("CUBE.STL", d, len, &m, &err);
  free(d);
  ENSURE(ok);
  ensure_cube(&m);
  sc_mesh_free(&m);
}

static void test_stl_ascii(void) {
  float tri[12][9];
  int n = cube_triangles(tri);
  char *text = malloc(20000);
  ENSURE(text != NULL);
  size_t at = (size_t)sprintf(text, "solid cube\n");
  for (int t = 0; t < n; ++t) {
    at += (size_t)sprintf(text + at, "  facet normal 0 0 0\n    outer loop\n");
    for (int v = 0; v < 3; ++v)
      at +=
          (size_t)sprintf(text + at, "      vertex %.9g %.9g %.9e\n",
                          tri[t][3 * v], tri[t][3 * v + 1], tri[t][3 * v + 2]);
    at += (size_t)sprintf(text + at, "    endloop\n  endfacet\n");
  }
  sprintf(text + at, "endsolid cube\n");
  scTriMesh m;
  scError err = {{0}};
  bool ok = sc_mesh_load_memory("cube.stl", (unsigned char *)text,
                                       strlen(text), &m, &err);
  if (!ok)
    fprintf(stderr, "%s\n", err.message);
  free(text);
  ENSURE(ok);
  ensure_cube(&m);
  sc_mesh_free(&m);
}

static bool load_text(const char *name, const char *text, scTriMesh *m,
                      scError *err) {
  return sc_mesh_load_memory(name, (const unsigned char *)text,
                                    strlen(text), m, err);
}

static void test_obj(void) {
  // A unit square as a quad (fan-split into 2 triangles) plus a triangle
  // with normals and negative indices.
  const char *obj = "# square\n"
                    "o square\n"
                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                    "vt 0 0\nvn 0 0 1\n"
                    "usemtl red\n"
                    "f 1/1 2/1 3/1 4/1\n"
                    "v 0 0 1\nv 1 0 1\nv 0 1 1\n"
                    "f -3//1 -2//1 -1//1\n";
  scTriMesh m;
  scError err = {{0}};
  bool ok = load_text("square.obj", obj, &m, &err);
  if (!ok)
    fprintf(stderr, "%s\n", err.message);
  ENSURE(ok);
  ENSURE(m.ntri == 3);
  ENSURE_NEAR(m.hi[2], 1.0, 0.0);
  ENSURE_NEAR(m.lo[0], 0.0, 0.0);
  for (size_t v = 0; v < 9; ++v)
    ENSURE_NEAR(m.vn[v * 6 + 5], 1.0, 1e-6);
  // The third triangle's corners are vertices 5, 6, 7.
  ENSURE_NEAR(m.vn[6 * 6 + 2], 1.0, 0.0);
  sc_mesh_free(&m);
}

static void test_bad_files(void) {
  struct {
    const char *name, *text, *needle;
  } cases[] = {
      {"bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n", "bad.obj:3:"},
      {"bad.obj", "v 0 0\n", "bad.obj:1:"},
      {"bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3:"},
      {"bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//7 2 3\n", "bad.obj:4:"},
      {"empty.obj", "# nothing\n", "no triangles"},
      {"bad.stl",
       "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
       "vertex 1 0 0\nvertex 1 zero 0\nendloop\nendfacet\n",
       "bad.stl:6:"},
      {"bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
       "ends inside"},
      {"bad.stl", "hello", "not an STL"},
      {"part.dae", "<COLLADA/>", "'.dae' is not supported"},
      {"noext", "v 1 2 3", "no extension"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    scTriMesh m;
    scError err = {{0}};
    bool ok = load_text(cases[i].name, cases[i].text, &m, &err);
    if (ok || !strstr(err.message, cases[i].needle))
      fprintf(stderr, "  case %zu: '%s'\n", i, err.message);
    ENSURE(!ok);
    ENSURE(strstr(err.message, cases[i].needle) != NULL);
  }
  // A binary STL whose count promises more than the file holds.
  size_t len;
  unsigned char *d = binary_stl("short", &len);
  ENSURE(d != NULL);
  put32(d + 80, 13);
  scTriMesh m;
  scError err = {{0}};
  bool ok = sc_mesh_load_memory("short.stl", d, len, &m, &err);
  free(d);
  ENSURE(!ok);
  ENSURE(strstr(err.message, "short.stl") != NULL);
  // A missing file.
  ok = sc_mesh_load("/nonexistent/x.stl", &m, &err);
  ENSURE(!ok);
  ENSURE(strstr(err.message, "cannot open") != NULL);
}

// Smooth normals across shallow edges: a cylinder-like ring of quads (12
// sides, 30 degrees apart) gets normals that point radially at each
// vertex, not per face.
static void test_smoothing(void) {
  char obj[4096];
  size_t at = 0;
  for (int i = 0; i < 12; ++i) {
    double a = 2 * M_PI * i / 12;
    at += (size_t)sprintf(obj + at, "v %.9f %.9f 0\nv %.9f %.9f 1\n", cos(a),
                          sin(a), cos(a), sin(a));
  }
  for (int i = 0; i < 12; ++i) {
    int j = (i + 1) % 12;
    at += (size_t)sprintf(obj + at, "f %d %d %d %d\n", 2 * i + 1, 2 * j + 1,
                          2 * j + 2, 2 * i + 2);
  }
  scTriMesh m;
  ENSURE(load_text("ring.obj", obj, &m, NULL));
  ENSURE(m.ntri == 24);
  for (size_t v = 0; v < m.ntri * 3; ++v) {
    const float *p = m.vn + v * 6, *n = p + 3;
    double r = sqrt(p[0] * p[0] + p[1] * p[1]);
    ENSURE_NEAR(n[0], p[0] / r, 1e-5);
    ENSURE_NEAR(n[1], p[1] / r, 1e-5);
    ENSURE_NEAR(n[2], 0.0, 1e-6);
  }
  sc_mesh_free(&m);
}

// --- mesh visuals
// -------------------------------------------------------------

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
  RUN_TEST(test_stl_binary, filter);
  RUN_TEST(test_stl_ascii, filter);
  RUN_TEST(test_obj, filter);
  RUN_TEST(test_bad_files, filter);
  RUN_TEST(test_smoothing, filter);
  RUN_TEST(test_mesh_visuals, filter);
  rmdir(g_dir);
  TEST_MAIN_END();
}
