// The mesh reader (src/io/mesh_file.c): STL binary and ASCII, OBJ, what
// the loaders read, smoothed normals and the messages for bad files.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_cube.h"
#include "sidcar/mesh_file.h"
#include "test.h"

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

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_stl_binary, filter);
  RUN_TEST(test_stl_ascii, filter);
  RUN_TEST(test_obj, filter);
  RUN_TEST(test_bad_files, filter);
  RUN_TEST(test_smoothing, filter);
  TEST_MAIN_END();
}
