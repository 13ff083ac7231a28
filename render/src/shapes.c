// Unit primitives tessellated once per renderer: box, cylinder, sphere,
// cone (the arrow heads). Smooth normals on curved surfaces, flat on faces.
#include <math.h>
#include <stdlib.h>

#include "render_internal.h"

typedef struct Builder {
  float *vn;
  size_t ntri, cap;
  bool failed;
} Builder;

// Appends one triangle (positions a, b, c with normals na, nb, nc).
static void tri(Builder *b, const double a[3], const double na[3],
                const double c1[3], const double n1[3], const double c2[3],
                const double n2[3]) {
  if (b->failed)
    return;
  if (b->ntri == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 64;
    float *vn = realloc(b->vn, cap * 18 * sizeof *vn);
    if (!vn) {
      b->failed = true;
      return;
    }
    b->vn = vn;
    b->cap = cap;
  }
  float *o = b->vn + b->ntri * 18;
  const double *pts[3] = {a, c1, c2}, *nrm[3] = {na, n1, n2};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) {
      o[k * 6 + i] = (float)pts[k][i];
      o[k * 6 + 3 + i] = (float)nrm[k][i];
    }
  b->ntri++;
}

static bool finish(Builder *b, scTriMesh *out) {
  if (b->failed) {
    free(b->vn);
    return false;
  }
  out->vn = b->vn;
  out->ntri = b->ntri;
  sc_mesh_bounds(out);
  return true;
}

static void quad(Builder *b, const double p0[3], const double p1[3],
                 const double p2[3], const double p3[3], const double n[3]) {
  tri(b, p0, n, p1, n, p2, n);
  tri(b, p0, n, p2, n, p3, n);
}

bool sc_render_shape_box(scTriMesh *out) {
  Builder b = {0};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      // Face normal along +-axis; u, v span the face, u x v = normal.
      int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      double n[3] = {0, 0, 0}, c[4][3];
      n[axis] = side;
      static const double uv[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = 0.5 * side;
        c[k][ua] = 0.5 * uv[k][0];
        c[k][va] = 0.5 * uv[k][1] * side;
      }
      quad(&b, c[0], c[1], c[2], c[3], n);
    }
  }
  return finish(&b, out);
}

bool sc_render_shape_cylinder(scTriMesh *out, int segments) {
  Builder b = {0};
  const double up[3] = {0, 0, 1}, down[3] = {0, 0, -1};
  const double top[3] = {0, 0, 0.5}, bottom[3] = {0, 0, -0.5};
  for (int i = 0; i < segments; ++i) {
    double a0 = 2.0 * M_PI * i / segments, a1 = 2.0 * M_PI * (i + 1) / segments;
    double n0[3] = {cos(a0), sin(a0), 0}, n1[3] = {cos(a1), sin(a1), 0};
    double b0[3] = {n0[0], n0[1], -0.5}, b1[3] = {n1[0], n1[1], -0.5};
    double t0[3] = {n0[0], n0[1], 0.5}, t1[3] = {n1[0], n1[1], 0.5};
    tri(&b, b0, n0, b1, n1, t1, n1);
    tri(&b, b0, n0, t1, n1, t0, n0);
    tri(&b, top, up, t0, up, t1, up);
    tri(&b, bottom, down, b1, down, b0, down);
  }
  return finish(&b, out);
}

bool sc_render_shape_sphere(scTriMesh *out, int segments, int rings) {
  Builder b = {0};
  for (int j = 0; j < rings; ++j) {
    double t0 = M_PI * j / rings, t1 = M_PI * (j + 1) / rings;
    for (int i = 0; i < segments; ++i) {
      double a0 = 2.0 * M_PI * i / segments,
             a1 = 2.0 * M_PI * (i + 1) / segments;
      double p00[3] = {sin(t0) * cos(a0), sin(t0) * sin(a0), cos(t0)};
      double p01[3] = {sin(t0) * cos(a1), sin(t0) * sin(a1), cos(t0)};
      double p10[3] = {sin(t1) * cos(a0), sin(t1) * sin(a0), cos(t1)};
      double p11[3] = {sin(t1) * cos(a1), sin(t1) * sin(a1), cos(t1)};
      // On a sphere the position is the normal; the poles' quads are
      // triangles.
      if (j > 0)
        tri(&b, p00, p00, p10, p10, p01, p01);
      if (j < rings - 1)
        tri(&b, p01, p01, p10, p10, p11, p11);
    }
  }
  return finish(&b, out);
}

bool sc_render_shape_cone(scTriMesh *out, int segments) {
  Builder b = {0};
  const double apex[3] = {0, 0, 1}, centre[3] = {0, 0, 0}, down[3] = {0, 0, -1};
  const double k = 1.0 / sqrt(2.0); // slant normal of a 45-degree cone
  for (int i = 0; i < segments; ++i) {
    double a0 = 2.0 * M_PI * i / segments, a1 = 2.0 * M_PI * (i + 1) / segments;
    double am = 0.5 * (a0 + a1);
    double p0[3] = {cos(a0), sin(a0), 0}, p1[3] = {cos(a1), sin(a1), 0};
    double n0[3] = {k * cos(a0), k * sin(a0), k},
           n1[3] = {k * cos(a1), k * sin(a1), k},
           nm[3] = {k * cos(am), k * sin(am), k};
    tri(&b, p0, n0, p1, n1, apex, nm);
    tri(&b, centre, down, p1, down, p0, down);
  }
  return finish(&b, out);
}


