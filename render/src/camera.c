// Pose algebra and the pinhole camera: look-at view, perspective
// projection, and the projection of a world point to pixels (the same
// model as OpenGL's gluLookAt and gluPerspective, written out so that the
// tests and the overlay can use it without a context).
#include <math.h>

#include "render_internal.h"
#include "sidcar/pose.h"
#include "sidcar/vec3.h"

// Rotation matrix (row-major) of a quaternion w, x, y, z, normalised here
// so that a slightly unnormalised input is harmless.
static void quat_matrix(const double q[4], double r[9]) {
  double u[4] = {q[0], q[1], q[2], q[3]};
  sc_quat_normalize(u);
  sc_quat_to_matrix(u, r);
}

void sc_render_pose_matrix(const scPose *p, double m[16]) {
  double r[9];
  quat_matrix(p->q, r);
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      m[col * 4 + row] = r[row * 3 + col];
    m[col * 4 + 3] = 0.0;
  }
  m[12] = p->p[0];
  m[13] = p->p[1];
  m[14] = p->p[2];
  m[15] = 1.0;
}

void sc_render_pose_apply(const scPose *p, const double v[3], double out[3]) {
  double r[9];
  quat_matrix(p->q, r);
  double o[3];
  for (int i = 0; i < 3; ++i)
    o[i] =
        r[i * 3] * v[0] + r[i * 3 + 1] * v[1] + r[i * 3 + 2] * v[2] + p->p[i];
  for (int i = 0; i < 3; ++i)
    out[i] = o[i];
}

scPose sc_render_pose_mul(const scPose *a, const scPose *b) {
  scPose out;
  double r[9];
  quat_matrix(a->q, r);
  for (int i = 0; i < 3; ++i)
    out.p[i] = a->p[i] + r[i * 3] * b->p[0] + r[i * 3 + 1] * b->p[1] +
               r[i * 3 + 2] * b->p[2];
  sc_quat_mul(a->q, b->q, out.q);
  return out;
}

static void normalize3(double v[3]) {
  double n = sqrt(sc_vec3_dot(v, v));
  if (n > 0.0)
    for (int i = 0; i < 3; ++i)
      v[i] /= n;
}

// Camera axes: s (image right), u (image up), f (forward).
static void view_axes(const scRenderView *v, double s[3], double u[3],
                      double f[3]) {
  for (int i = 0; i < 3; ++i)
    f[i] = v->target[i] - v->eye[i];
  normalize3(f);
  sc_vec3_cross(f, v->up, s);
  normalize3(s);
  sc_vec3_cross(s, f, u);
}

void sc_render_view_matrices(const scRenderView *v, double view[16],
                             double proj[16]) {
  double s[3], u[3], f[3];
  view_axes(v, s, u, f);
  for (int c = 0; c < 3; ++c) {
    view[c * 4 + 0] = s[c];
    view[c * 4 + 1] = u[c];
    view[c * 4 + 2] = -f[c];
    view[c * 4 + 3] = 0.0;
  }
  view[12] = -(s[0] * v->eye[0] + s[1] * v->eye[1] + s[2] * v->eye[2]);
  view[13] = -(u[0] * v->eye[0] + u[1] * v->eye[1] + u[2] * v->eye[2]);
  view[14] = f[0] * v->eye[0] + f[1] * v->eye[1] + f[2] * v->eye[2];
  view[15] = 1.0;

  double aspect = (double)v->width / (double)v->height;
  double fy = 1.0 / tan(0.5 * v->fov_deg * M_PI / 180.0);
  for (int i = 0; i < 16; ++i)
    proj[i] = 0.0;
  proj[0] = fy / aspect;
  proj[5] = fy;
  proj[10] = (v->far_m + v->near_m) / (v->near_m - v->far_m);
  proj[11] = -1.0;
  proj[14] = 2.0 * v->far_m * v->near_m / (v->near_m - v->far_m);
}

bool sc_render_project(const scRenderView *v, const double world[3],
                       double pixel[2]) {
  double s[3], u[3], f[3], d[3];
  view_axes(v, s, u, f);
  for (int i = 0; i < 3; ++i)
    d[i] = world[i] - v->eye[i];
  double depth = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
  if (!(depth > 0.0))
    return false;
  double x = d[0] * s[0] + d[1] * s[1] + d[2] * s[2];
  double y = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
  double t = tan(0.5 * v->fov_deg * M_PI / 180.0);
  double aspect = (double)v->width / (double)v->height;
  double nx = x / (depth * t * aspect), ny = y / (depth * t);
  pixel[0] = 0.5 * (nx + 1.0) * v->width;
  pixel[1] = 0.5 * (1.0 - ny) * v->height;
  return true;
}
