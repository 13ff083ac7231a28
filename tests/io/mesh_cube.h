// A unit cube centred at the origin as mesh files are written (its 12
// triangles, outward winding; a binary STL of it), for the mesh reader's
// test (tests/io/mesh_file_test.c) and the renderer's mesh visuals
// (tests/render/render_mesh_test.c).
#ifndef SIDCAR_TESTS_IO_MESH_CUBE_H
#define SIDCAR_TESTS_IO_MESH_CUBE_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

// The 12 triangles of the cube, each as 3 vertices x, y, z; returns 12.
// Face (axis a, side s): corners in the plane of axes u = a + 1, v = a + 2
// (cyclic), counter-clockwise seen from outside.
static inline int cube_triangles(float tri[12][9]) {
  static const float corner[4][2] = {
      {-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}};
  static const int order[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 2, 1, 0, 3, 2}};
  int t = 0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) { // 0: +a, 1: -a
      int u = (a + 1) % 3, v = (a + 2) % 3;
      for (int k = 0; k < 6; ++k) {
        float *p = &tri[t + k / 3][3 * (k % 3)];
        const float *c = corner[order[side][k]];
        p[a] = side ? -0.5f : 0.5f;
        p[u] = c[0];
        p[v] = c[1];
      }
      t += 2;
    }
  return t;
}

static inline void put32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)v;
  p[1] = (unsigned char)(v >> 8);
  p[2] = (unsigned char)(v >> 16);
  p[3] = (unsigned char)(v >> 24);
}

// A binary STL of the cube; `header` starts the 80-byte header (binary
// files that begin with "solid" exist and must still read as binary).
// The caller frees; NULL when out of memory.
static inline unsigned char *binary_stl(const char *header, size_t *len) {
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

#endif
