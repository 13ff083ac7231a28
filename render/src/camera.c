// Pose algebra and the camera: the camera's checks, the framing of a scene
// (fitting the model's bounding box in view, following or orbiting a link,
// the clipping planes), the look-at view, perspective projection, and the
// projection of a world point to pixels (the same model as OpenGL's
// gluLookAt and gluPerspective, written out so that the tests and the
// overlay can use it without a context).
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "sidcar/pose.h"
#include "sidcar/vec3.h"

// The model fills this fraction of the image's half-width or half-height
// when the camera frames it.
static const double kFrameFill = 0.85;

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

// --- framing ----------------------------------------------------------------

bool sc_render_camera_check(const scRenderScene *s, scError *err) {
  const scRenderCamera *c = &s->camera;
  if (!(c->fov_deg > 1.0 && c->fov_deg < 170.0)) {
    sc_error_set(err,
                 "render: camera field of view %g deg is out of range "
                 "(1 to 170)",
                 c->fov_deg);
    return false;
  }
  if (c->mode < SC_CAMERA_FRAME || c->mode > SC_CAMERA_ORBIT) {
    sc_error_set(err, "render: unknown camera mode %d", (int)c->mode);
    return false;
  }
  if (c->mode == SC_CAMERA_FIXED) {
    double d = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (!isfinite(c->eye[i]) || !isfinite(c->target[i])) {
        sc_error_set(err, "render: camera eye and target must be finite");
        return false;
      }
      d += (c->eye[i] - c->target[i]) * (c->eye[i] - c->target[i]);
    }
    if (!(d > 0.0)) {
      sc_error_set(err, "render: camera eye and target are the same point");
      return false;
    }
  } else {
    if (!isfinite(c->azimuth_deg) || !(c->elevation_deg > -90.0) ||
        !(c->elevation_deg < 90.0) || !(c->distance_m >= 0.0) ||
        !isfinite(c->distance_m) || !isfinite(c->orbit_rate_deg_s)) {
      sc_error_set(err, "render: camera azimuth, elevation (-90..90 deg), "
                        "distance (>= 0 m) or orbit rate out of range");
      return false;
    }
    if (c->mode == SC_CAMERA_FOLLOW &&
        (!s->model || c->link < 0 || c->link >= s->model->nlink)) {
      sc_error_set(err,
                   "render: camera follows link %d, which the model "
                   "does not have",
                   c->link);
      return false;
    }
    if (c->mode == SC_CAMERA_ORBIT && c->link >= 0 &&
        (!s->model || c->link >= s->model->nlink)) {
      sc_error_set(err,
                   "render: camera orbits link %d, which the model "
                   "does not have",
                   c->link);
      return false;
    }
  }
  return true;
}

static double ground_z(const scRenderGround *g, double x) {
  return g->height_m + x * tan(g->slope_rad);
}

double sc_render_grid_spacing(const scRenderGround *g, const double lo[3],
                              const double hi[3]) {
  if (g->grid_m > 0.0)
    return g->grid_m;
  double size = fmax(hi[0] - lo[0], hi[1] - lo[1]);
  if (!(size > 0.0))
    size = 1.0;
  return pow(10.0, floor(log10(0.5 * size)));
}

// The view for a scene whose visuals span lo..hi (lo > hi: none).
void sc_render_resolve_view(const scRenderScene *s, const double lo_in[3],
                            const double hi_in[3], int width, int height,
                            scRenderView *v) {
  const scRenderCamera *c = &s->camera;
  double lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = lo_in[i] <= hi_in[i] ? lo_in[i] : -0.5;
    hi[i] = lo_in[i] <= hi_in[i] ? hi_in[i] : 0.5;
  }
  double centre[3], radius = 0.0;
  for (int i = 0; i < 3; ++i) {
    centre[i] = 0.5 * (lo[i] + hi[i]);
    radius += 0.25 * (hi[i] - lo[i]) * (hi[i] - lo[i]);
  }
  radius = sqrt(radius);
  if (!(radius > 1e-6))
    radius = 1e-6;
  memset(v, 0, sizeof *v);
  v->fov_deg = c->fov_deg;
  v->width = width;
  v->height = height;
  if (c->mode == SC_CAMERA_FIXED) {
    memcpy(v->eye, c->eye, sizeof v->eye);
    memcpy(v->target, c->target, sizeof v->target);
  } else {
    bool on_link = c->mode == SC_CAMERA_FOLLOW ||
                   (c->mode == SC_CAMERA_ORBIT && c->link >= 0);
    if (on_link) {
      const double *p = s->link_pose[c->link].p;
      for (int i = 0; i < 3; ++i)
        v->target[i] = p[i] + c->target[i];
    } else {
      memcpy(v->target, centre, sizeof centre);
    }
    double az = c->azimuth_deg;
    if (c->mode == SC_CAMERA_ORBIT)
      az += c->orbit_rate_deg_s * s->overlay.time_s;
    az *= M_PI / 180.0;
    double el = c->elevation_deg * M_PI / 180.0;
    double dir[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
    double dist = c->distance_m;
    if (!(dist > 0.0)) {
      // The distance at which every corner of the box is inside the
      // frame: for a corner at lateral offsets x, y and depth z towards
      // the camera, |x| <= (d - z) tan(half fov), and the same for y.
      double f[3] = {-dir[0], -dir[1], -dir[2]};
      double up[3] = {0, 0, 1};
      if (fabs(dir[2]) > 0.999) { // looking straight down or up
        up[1] = 1.0;
        up[2] = 0.0;
      }
      double sx[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                      f[0] * up[1] - f[1] * up[0]};
      double n = sqrt(sx[0] * sx[0] + sx[1] * sx[1] + sx[2] * sx[2]);
      for (int i = 0; i < 3; ++i)
        sx[i] /= n;
      double uy[3] = {sx[1] * f[2] - sx[2] * f[1], sx[2] * f[0] - sx[0] * f[2],
                      sx[0] * f[1] - sx[1] * f[0]};
      double ty = tan(0.5 * c->fov_deg * M_PI / 180.0) * kFrameFill;
      double tx = ty * width / height;
      dist = 0.0;
      for (int k = 0; k < 8; ++k) {
        double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
                       k & 4 ? hi[2] : lo[2]};
        double rel[3] = {p[0] - v->target[0], p[1] - v->target[1],
                         p[2] - v->target[2]};
        double x = rel[0] * sx[0] + rel[1] * sx[1] + rel[2] * sx[2];
        double y = rel[0] * uy[0] + rel[1] * uy[1] + rel[2] * uy[2];
        double z = rel[0] * dir[0] + rel[1] * dir[1] + rel[2] * dir[2];
        dist = fmax(dist, z + fabs(x) / tx);
        dist = fmax(dist, z + fabs(y) / ty);
        dist = fmax(dist, z + 0.05 * radius);
      }
    }
    for (int i = 0; i < 3; ++i)
      v->eye[i] = v->target[i] + dist * dir[i];
  }
  double f[3], len = 0.0;
  for (int i = 0; i < 3; ++i) {
    f[i] = v->target[i] - v->eye[i];
    len += f[i] * f[i];
  }
  len = sqrt(len);
  v->up[2] = 1.0;
  if (fabs(f[2]) > 0.999 * len) { // looking straight down or up
    v->up[1] = 1.0;
    v->up[2] = 0.0;
  }
  // Clipping: far enough for the ground's fogged edge, near as far out as
  // the model and the ground below the eye allow.
  double d_centre = 0.0;
  for (int i = 0; i < 3; ++i)
    d_centre += (centre[i] - v->eye[i]) * (centre[i] - v->eye[i]);
  d_centre = sqrt(d_centre);
  double extent = fmax(100.0 * sc_render_grid_spacing(&s->ground, lo, hi),
                       20.0 * (d_centre + radius));
  v->far_m = 1.5 * extent;
  double near = 0.5 * (d_centre - radius);
  if (s->ground.show) {
    double above = fabs(v->eye[2] - ground_z(&s->ground, v->eye[0])) *
                   cos(s->ground.slope_rad);
    near = fmin(near, 0.5 * above);
  }
  v->near_m = fmax(near, 1e-4 * v->far_m);
}
