// Frames of the mode shapes (modes_frames.h).
#include "modes_frames.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#ifdef SIDCAR_HAVE_RENDER
#include "sidcar/render.h"
#endif

#ifndef SIDCAR_HAVE_RENDER
bool sc_modes_frames_write(const scModesFramesDef *def, const scModel *m,
                           const scSimOptions *sim, const scModesResult *r,
                           scError *err) {
  (void)def, (void)m, (void)sim, (void)r;
  sc_error_set(err, "option --frames: this sidcar is built without the "
                    "renderer");
  return false;
}
#else

static const double kPi = 3.14159265358979323846;

// The links' poses with every moving body displaced by s times its shape
// (a rotation about its centre of mass by s dtheta, then s dp).
static void displaced(const scModel *m, const scModesResult *r,
                      const scMode *md, double s, scPose *out) {
  for (int l = 0; l < m->nlink; ++l) {
    out[l] = r->link_pose[l];
    int k = -1;
    for (int i = 0; i < r->nmoving; ++i)
      if (r->moving_body[i] == m->link[l].body) k = i;
    if (k < 0) continue;
    const double *sh = md->body_shape + 6 * k, *c = r->body_com + 3 * k;
    double th[3] = {s * sh[3], s * sh[4], s * sh[5]};
    double angle = sqrt(th[0] * th[0] + th[1] * th[1] + th[2] * th[2]);
    double dq[4] = {1, 0, 0, 0};
    if (angle > 0.0) {
      double axis[3] = {th[0] / angle, th[1] / angle, th[2] / angle};
      sc_quat_axis_angle(axis, angle, dq);
    }
    double rel[3], rot[3];
    for (int i = 0; i < 3; ++i) rel[i] = r->link_pose[l].p[i] - c[i];
    sc_quat_rotate(dq, rel, rot);
    for (int i = 0; i < 3; ++i) out[l].p[i] = c[i] + rot[i] + s * sh[i];
    sc_quat_mul(dq, r->link_pose[l].q, out[l].q);
  }
}

// The scale that moves the shape's farthest point (a body's translation
// plus its rotation times the model's half size) by `amplitude`.
static double shape_scale(const scModesResult *r, const scMode *md,
                          double half_size, double amplitude) {
  double big = 0.0;
  for (int k = 0; k < r->nmoving; ++k) {
    const double *sh = md->body_shape + 6 * k;
    double d = sqrt(sh[0] * sh[0] + sh[1] * sh[1] + sh[2] * sh[2]) +
               half_size * sqrt(sh[3] * sh[3] + sh[4] * sh[4] + sh[5] * sh[5]);
    if (d > big) big = d;
  }
  return big > 0.0 ? amplitude / big : 0.0;
}

static bool write_mode(scRenderer *rd, const scModesFramesDef *def,
                       const scModel *m, const scModesResult *r, int k,
                       const scRenderCamera *cam, double ground_z,
                       double half_size, scPose *pose, scError *err) {
  const scMode *md = &r->mode[k];
  char dir[4200], title[SC_RENDER_LINE];
  snprintf(dir, sizeof dir, "%s/mode_%d", def->dir, k + 1);
  snprintf(title, sizeof title, "%s: mode %d, %.3f Hz, zeta %.4f", m->name,
           k + 1, md->f_undamped, md->zeta);
  scFrameWriterDef wd = sc_frame_writer_default_def(def->width, def->height);
  wd.frames_dir = dir;
  scFrameWriter *w = sc_frame_writer_create(&wd, err);
  if (!w) return false;
  double scale = shape_scale(r, md, half_size, def->amplitude);
  int n = (int)ceil(def->cycles * def->frames_per_cycle);
  bool ok = true;
  for (int i = 0; ok && i < n; ++i) {
    double s = scale * sin(2.0 * kPi * i / def->frames_per_cycle);
    displaced(m, r, md, s, pose);
    scRenderScene sc = sc_render_scene_default(m, pose);
    sc.camera = *cam;
    sc.ground.height_m = ground_z;
    sc.overlay.title = title;
    ok = sc_render_frame(rd, &sc, err) &&
         sc_frame_writer_push(w, sc_renderer_pixels(rd), err);
  }
  scError close_err = {{0}};
  bool closed = sc_frame_writer_close(w, &close_err);
  if (ok && !closed) *err = close_err;
  return ok && closed;
}

bool sc_modes_frames_write(const scModesFramesDef *def, const scModel *m,
                           const scSimOptions *sim, const scModesResult *r,
                           scError *err) {
  (void)sim;
  scRendererDef rdef = sc_renderer_default_def();
  rdef.width = def->width;
  rdef.height = def->height;
  scRenderer *rd = sc_renderer_create(&rdef, err);
  if (!rd) return false;
  scPose *pose = sc_calloc((size_t)m->nlink + 1, sizeof *pose);
  bool ok = pose != NULL;
  if (!ok) sc_error_set(err, "out of memory");
  // One still camera for every mode, framing the model at rest.
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  scRenderScene sc = sc_render_scene_default(m, r->link_pose);
  scRenderView v;
  if (ok) ok = sc_render_view(rd, &sc, &v, err);
  if (ok) sc_render_bounds(rd, m, r->link_pose, m->nlink, lo, hi);
  double half = 0.5 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                           (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
  scRenderCamera cam = sc.camera;
  cam.mode = SC_CAMERA_FIXED;
  memcpy(cam.eye, v.eye, sizeof v.eye);
  memcpy(cam.target, v.target, sizeof v.target);
  cam.fov_deg = v.fov_deg;
  for (int k = 0; ok && k < r->nmode; ++k)
    ok = write_mode(rd, def, m, r, k, &cam, lo[2], 0.5 * half, pose, err);
  free(pose);
  sc_renderer_free(rd);
  return ok;
}
#endif
