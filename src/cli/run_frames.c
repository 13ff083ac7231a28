// Animation frames of a run (see run_frames.h).
#include "run_frames.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/render.h"

// A frame's state, copied on the simulation's thread when the frame is
// due; drawn and encoded on the render thread, so drawing overlaps the
// simulation (the run with frames costs about the slower of the two).
// (Which of the values a run has is fixed when the frames are made: the
// scRunFrames sources below, read-only once the render thread runs.)
typedef struct Snapshot {
  double t;                  // [s]
  double engine_rad_s;       // [rad/s]
  double speed_m_s;          // the vehicle's [m/s]
  int gear;                  // 0 = neutral
  scPose *poses;             // nlink + 1
  scRenderArrow *arrow;      // nbushing + 1
  int narrow;
} Snapshot;

// Snapshots in flight: bounds memory (a few kB each) and the lag. Deep
// enough that the simulation seldom waits for the frames, whose work
// alone seldom keeps both cores busy: the run with frames took 1.31x the
// run without with 3, 1.23x with 12, 1.21x with 48 (session 9's first
// steps), and with the frames' work of its end 1.16 - 1.25x with 48,
// 1.16 - 1.19x with 160 (docs/render.md). The car's frames fall about 40
// behind by the end of its 376; at close (or an interrupted run) the
// queued ones are drawn, 128 at most: about a second.
enum { kQueue = 128 };

struct scRunFrames {
  scRunFramesDef def;
  const scModel *m;
  scRendererDef renderer_def;
  scRenderer *renderer;      // made and used by the render thread
  scPose *warm_poses;        // the model as it stands when the frames are
                             // made: a first drawing that is not kept
  scFrameWriter *writer;
  const double *engine_rpm;  // a recorded engine speed, if the model has one
  const double *vehicle_speed; // the vehicle's speed probe, if any
  int gear_input;            // the `gear` input's id, or -1
  double arrow_m_per_n;      // set with the first frame, before it is queued
  long count;                // frames queued (simulation thread)
  // render thread only: the still camera and the drawn ground, resolved at
  // the first frame
  scRenderCamera camera;
  bool camera_fixed;
  double ground_z;           // drawn ground height [m]
  long drawn;                // frames drawn
  // the queue, under mu
  pthread_t thread;
  bool started;
  pthread_mutex_t mu;
  pthread_cond_t changed;
  Snapshot slot[kQueue];
  int head, queued;          // slot[head] is drawn next; queued in use
  bool closing, failed;
  scError error;             // the render thread's first error
};

static void warn(void *user, const char *msg) {
  (void)user;
  fprintf(stderr, "warning: %s\n", msg);
}

// What every drawing of the run has: the model at these poses, the road's
// slope, the title and time lines, the follow camera if asked.
static scRenderScene base_scene(const scRunFrames *f, const scPose *poses) {
  scRenderScene s = sc_render_scene_default(f->m, poses);
  s.ground.slope_rad = f->def.slope_rad;
  s.overlay.title = f->m->name;
  s.overlay.has_time = true;
  if (f->def.follow) {
    s.camera.mode = SC_CAMERA_FOLLOW;
    s.camera.link = sc_model_link_index(f->m, f->def.follow);
  }
  return s;
}

// Draws one snapshot and hands the image to the writer (render thread).
static bool draw(scRunFrames *f, const Snapshot *snap, scError *err) {
  const scModel *m = f->m;
  scRenderScene s = base_scene(f, snap->poses);
  if (!f->def.ground && f->drawn == 0) {
    // No ground in the run: draw it under the model as it stands at t = 0.
    double lo[3], hi[3];
    if (sc_render_bounds(f->renderer, m, snap->poses, m->nlink, lo, hi))
      f->ground_z = lo[2];
  }
  s.ground.height_m = f->def.ground ? 0.0 : f->ground_z;
  s.overlay.time_s = snap->t;
  s.overlay.has_engine_speed = f->engine_rpm != NULL;
  s.overlay.engine_speed_rad_s = snap->engine_rad_s;
  s.overlay.has_vehicle_speed = f->vehicle_speed != NULL;
  s.overlay.vehicle_speed_m_s = snap->speed_m_s;
  s.overlay.has_gear = f->gear_input >= 0;
  s.overlay.gear = snap->gear;
  if (f->def.arrows) {
    s.overlay.arrow = snap->arrow;
    s.overlay.narrow = snap->narrow;
    s.overlay.arrow_m_per_n = f->arrow_m_per_n;
  }
  if (!f->def.follow && !f->camera_fixed) {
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
  }
  if (!f->def.follow) s.camera = f->camera; // (a follow one: base_scene's)
  // Drawn straight into the writer's next slot: no copy of the image.
  // (Finishing it on the writer's worker instead, the CPU's ground, fxaa
  // and text beside the next frame's OpenGL, cost 0.4 ms more CPU a frame
  // and no wall time: the cores are busy either way.)
  unsigned char *slot = sc_frame_writer_slot(f->writer, err);
  if (!slot || !sc_render_frame_rows(f->renderer, &s, slot,
                                     sc_frame_writer_stride(f->writer), err))
    return false;
  sc_frame_writer_queue(f->writer);
  f->drawn++;
  return true;
}

// The renderer made, and a drawing of the model as it stood when the
// frames were made, not kept: llvmpipe compiles its shaders at their first
// use (the first frames took 60 and 18 ms against 7 after), and making the
// renderer takes 50 ms: here both overlap the settle instead of delaying
// the run. It draws into the renderer's own image and changes nothing a
// frame depends on.
static bool start_renderer(scRunFrames *f, scError *err) {
  f->renderer = sc_renderer_create(&f->renderer_def, err);
  if (!f->renderer) return false;
  scRenderScene s = base_scene(f, f->warm_poses);
  for (int i = 0; i < 2; ++i)
    if (!sc_render_frame(f->renderer, &s, err)) return false;
  return true;
}

// The render thread: makes the renderer, then draws the queued snapshots
// in order until closed; after an error it only empties the queue (the
// run stops at its next frame or at close).
static void *render_thread(void *arg) {
  scRunFrames *f = arg;
  scError start_err = {{0}};
  bool started = start_renderer(f, &start_err);
  pthread_mutex_lock(&f->mu);
  if (!started) {
    f->failed = true;
    f->error = start_err;
  }
  for (;;) {
    while (f->queued == 0 && !f->closing) pthread_cond_wait(&f->changed, &f->mu);
    if (f->queued == 0) break;
    Snapshot *snap = &f->slot[f->head];
    bool skip = f->failed;
    pthread_mutex_unlock(&f->mu);
    scError e = {{0}};
    bool ok = skip || draw(f, snap, &e);
    pthread_mutex_lock(&f->mu);
    if (!ok && !f->failed) {
      f->failed = true;
      f->error = e;
    }
    f->head = (f->head + 1) % kQueue;
    f->queued--;
    pthread_cond_broadcast(&f->changed);
  }
  pthread_mutex_unlock(&f->mu);
  return NULL;
}

static void free_frames(scRunFrames *f) {
  if (f->renderer) sc_renderer_free(f->renderer);
  free(f->warm_poses);
  for (int i = 0; i < kQueue; ++i) {
    free(f->slot[i].poses);
    free(f->slot[i].arrow);
  }
  free(f);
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
  f->m = m;
  for (int i = 0; i < kQueue; ++i) {
    f->slot[i].poses = calloc((size_t)m->nlink + 1, sizeof *f->slot[i].poses);
    f->slot[i].arrow = calloc((size_t)m->nbushing + 1, sizeof *f->slot[i].arrow);
    if (!f->slot[i].poses || !f->slot[i].arrow) {
      sc_error_set(err, "out of memory");
      free_frames(f);
      return NULL;
    }
  }
  scRendererDef rd = sc_renderer_default_def();
  rd.width = def->width;
  rd.height = def->height;
  rd.warn = warn;
  rd.warn_unresolved = false; // the loader warned about missing meshes
  f->renderer_def = rd;
  // The environment set here, before other threads run: the renderer is
  // made on the render thread.
  sc_renderer_set_raster_threads(&rd);
  f->warm_poses = calloc((size_t)m->nlink + 1, sizeof *f->warm_poses);
  if (!f->warm_poses) {
    sc_error_set(err, "out of memory");
    free_frames(f);
    return NULL;
  }
  sc_sim_link_poses(sim, f->warm_poses);
  scFrameWriterDef wd = sc_frame_writer_default_def(def->width, def->height);
  wd.frames_dir = def->frames_dir;
  wd.video_path = def->video;
  wd.fps = def->fps;
  f->writer = sc_frame_writer_create(&wd, err);
  if (!f->writer) {
    free_frames(f);
    return NULL;
  }
  for (int i = 0; i < sc_sim_probe_count(sim); ++i) {
    const char *name = sc_sim_probe_name(sim, i);
    if (strstr(name, "engine_speed[rpm]")) f->engine_rpm = sc_sim_probe_source(sim, i);
    if (strcmp(name, "vehicle.speed[m/s]") == 0)
      f->vehicle_speed = sc_sim_probe_source(sim, i);
  }
  f->gear_input = sc_sim_input_id(sim, "gear");
  pthread_mutex_init(&f->mu, NULL);
  pthread_cond_init(&f->changed, NULL);
  if (pthread_create(&f->thread, NULL, render_thread, f) != 0) {
    sc_error_set(err, "frames: cannot start the render thread");
    sc_frame_writer_close(f->writer, NULL);
    pthread_mutex_destroy(&f->mu);
    pthread_cond_destroy(&f->changed);
    free_frames(f);
    return NULL;
  }
  f->started = true;
  return f;
}

bool sc_run_frames_step(scRunFrames *f, const scSim *sim, scError *err) {
  double t = sc_sim_time(sim);
  // Frame k is due at t = k / fps (a half step of slack against round-off).
  if (t + 1e-9 < (double)f->count / f->def.fps) return true;
  const scModel *m = f->m;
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
  pthread_mutex_lock(&f->mu);
  while (f->queued == kQueue && !f->failed) pthread_cond_wait(&f->changed, &f->mu);
  if (f->failed) {
    *err = f->error;
    pthread_mutex_unlock(&f->mu);
    return false;
  }
  Snapshot *snap = &f->slot[(f->head + f->queued) % kQueue];
  pthread_mutex_unlock(&f->mu);
  // The slot is the simulation thread's until it is queued.
  snap->t = t;
  snap->engine_rad_s = f->engine_rpm ? *f->engine_rpm * M_PI / 30.0 : 0.0;
  snap->speed_m_s = f->vehicle_speed ? *f->vehicle_speed : 0.0;
  snap->gear = f->gear_input >= 0
                   ? (int)lround(sc_sim_input_value(sim, f->gear_input))
                   : 0;
  sc_sim_link_poses(sim, snap->poses);
  snap->narrow = 0;
  if (f->def.arrows) {
    for (int i = 0; i < m->nbushing; ++i) {
      const scOdeBushing *b = sc_sim_bushing(sim, i);
      dVector3 p;
      dBodyGetRelPointPos(b->def.body2, b->def.pos2[0], b->def.pos2[1],
                          b->def.pos2[2], p);
      scRenderArrow *a = &snap->arrow[snap->narrow++];
      for (int k = 0; k < 3; ++k) {
        a->point[k] = p[k];
        a->force[k] = b->force_world[k];
      }
    }
  }
  pthread_mutex_lock(&f->mu);
  f->queued++;
  pthread_cond_broadcast(&f->changed);
  pthread_mutex_unlock(&f->mu);
  f->count++;
  return true;
}

long sc_run_frames_count(const scRunFrames *f) { return f ? f->count : 0; }

bool sc_run_frames_close(scRunFrames *f, scError *err) {
  if (!f) return true;
  bool ok = true;
  if (f->started) {
    pthread_mutex_lock(&f->mu);
    f->closing = true;
    pthread_cond_broadcast(&f->changed);
    pthread_mutex_unlock(&f->mu);
    pthread_join(f->thread, NULL);
    if (f->failed) {
      ok = false;
      if (err) *err = f->error;
    }
    pthread_mutex_destroy(&f->mu);
    pthread_cond_destroy(&f->changed);
  }
  scError werr = {{0}};
  if (f->writer && !sc_frame_writer_close(f->writer, &werr) && ok) {
    ok = false;
    if (err) *err = werr;
  }
  free_frames(f);
  return ok;
}
