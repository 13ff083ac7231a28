// Animation frames of a run (see run_frames.h).
#include "run_frames.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/render.h"

struct scRunFrames {
  scRunFramesDef def;
  scRenderer *renderer;
  scFrameWriter *writer;
  scPose *poses;
  scRenderArrow *arrow;
  int narrow;
  double arrow_m_per_n;
  const double *engine_rpm;  // a recorded engine speed, if the model has one
  scRenderCamera camera;     // resolved at the first frame
  bool camera_fixed;
  double ground_z;           // drawn ground height [m]
  long count;
};

static void warn(void *user, const char *msg) {
  (void)user;
  fprintf(stderr, "warning: %s\n", msg);
}

scRunFrames *sc_run_frames_create(const scRunFramesDef *def, const scSim *sim,
                                  scError *err) {
  const scModel *m = sc_sim_model(sim);
  if (def->follow && sc_model_link_index(m, def->follow) < 0) {
    sc_error_set(err, "option --follow: no link '%s' in %s", def->follow,
                 m->path);
    return NULL;
  }
  scRunFrames *f = calloc(1, sizeof *f);
  if (!f) {
    sc_error_set(err, "out of memory");
    return NULL;
  }
  f->def = *def;
  f->poses = calloc((size_t)m->nlink + 1, sizeof *f->poses);
  f->arrow = calloc((size_t)m->nbushing + 1, sizeof *f->arrow);
  if (!f->poses || !f->arrow) {
    sc_error_set(err, "out of memory");
    sc_run_frames_close(f, NULL);
    return NULL;
  }
  scRendererDef rd = sc_renderer_default_def();
  rd.width = def->width;
  rd.height = def->height;
  rd.warn = warn;
  rd.warn_unresolved = false; // the loader warned about missing meshes
  f->renderer = sc_renderer_create(&rd, err);
  if (!f->renderer) {
    sc_run_frames_close(f, NULL);
    return NULL;
  }
  scFrameWriterDef wd = sc_frame_writer_default_def(def->width, def->height);
  wd.frames_dir = def->frames_dir;
  wd.video_path = def->video;
  wd.fps = def->fps;
  f->writer = sc_frame_writer_create(&wd, err);
  if (!f->writer) {
    sc_run_frames_close(f, NULL);
    return NULL;
  }
  for (int i = 0; i < sc_sim_probe_count(sim); ++i)
    if (strstr(sc_sim_probe_name(sim, i), "engine_speed[rpm]"))
      f->engine_rpm = sc_sim_probe_source(sim, i);
  return f;
}

bool sc_run_frames_step(scRunFrames *f, const scSim *sim, scError *err) {
  double t = sc_sim_time(sim);
  // Frame k is due at t = k / fps (a half step of slack against round-off).
  if (t + 1e-9 < (double)f->count / f->def.fps) return true;
  const scModel *m = sc_sim_model(sim);
  if (f->count == 0) {
    // Arrows: the largest mount force at t = 0 (the static one after a
    // settle) is drawn 0.25 m long.
    double fmax = 0.0;
    for (int i = 0; i < m->nbushing; ++i) {
      const double *fw = sc_sim_bushing(sim, i)->force_world;
      double n = sqrt(fw[0] * fw[0] + fw[1] * fw[1] + fw[2] * fw[2]);
      if (n > fmax) fmax = n;
    }
    f->arrow_m_per_n = fmax > 0.0 ? 0.25 / fmax : 1e-3;
  }
  sc_sim_link_poses(sim, f->poses);
  scRenderScene s = sc_render_scene_default(m, f->poses);
  s.ground.slope_rad = f->def.slope_rad;
  if (!f->def.ground && f->count == 0) {
    // No ground in the run: draw it under the model as it stands at t = 0.
    double lo[3], hi[3];
    if (sc_render_bounds(f->renderer, m, f->poses, m->nlink, lo, hi))
      f->ground_z = lo[2];
  }
  s.ground.height_m = f->def.ground ? 0.0 : f->ground_z;
  s.overlay.title = m->name;
  s.overlay.has_time = true;
  s.overlay.time_s = t;
  if (f->engine_rpm) {
    s.overlay.has_engine_speed = true;
    s.overlay.engine_speed_rad_s = *f->engine_rpm * M_PI / 30.0;
  }
  if (f->def.arrows) {
    f->narrow = 0;
    for (int i = 0; i < m->nbushing; ++i) {
      const scOdeBushing *b = sc_sim_bushing(sim, i);
      dVector3 p;
      dBodyGetRelPointPos(b->def.body2, b->def.pos2[0], b->def.pos2[1],
                          b->def.pos2[2], p);
      scRenderArrow *a = &f->arrow[f->narrow++];
      for (int k = 0; k < 3; ++k) {
        a->point[k] = p[k];
        a->force[k] = b->force_world[k];
      }
    }
    s.overlay.arrow = f->arrow;
    s.overlay.narrow = f->narrow;
    s.overlay.arrow_m_per_n = f->arrow_m_per_n;
  }
  if (f->def.follow) {
    s.camera.mode = SC_CAMERA_FOLLOW;
    s.camera.link = sc_model_link_index(m, f->def.follow);
  } else if (f->camera_fixed) {
    s.camera = f->camera;
  } else {
    // Frame the model as it stands at t = 0, then keep that view so the
    // motion shows against a still camera.
    scRenderView v;
    if (!sc_render_view(f->renderer, &s, &v, err)) return false;
    f->camera = s.camera;
    f->camera.mode = SC_CAMERA_FIXED;
    memcpy(f->camera.eye, v.eye, sizeof v.eye);
    memcpy(f->camera.target, v.target, sizeof v.target);
    f->camera.fov_deg = v.fov_deg;
    f->camera_fixed = true;
    s.camera = f->camera;
  }
  if (!sc_render_frame(f->renderer, &s, err)) return false;
  if (!sc_frame_writer_push(f->writer, sc_renderer_pixels(f->renderer), err))
    return false;
  f->count++;
  return true;
}

long sc_run_frames_count(const scRunFrames *f) { return f ? f->count : 0; }

bool sc_run_frames_close(scRunFrames *f, scError *err) {
  if (!f) return true;
  bool ok = true;
  if (f->writer) ok = sc_frame_writer_close(f->writer, err);
  if (f->renderer) sc_renderer_free(f->renderer);
  free(f->poses);
  free(f->arrow);
  free(f);
  return ok;
}
