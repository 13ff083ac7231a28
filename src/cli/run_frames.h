// Animation frames of a run: renders the model at its current pose when a
// frame is due (every 1/fps of simulated time, from t = 0) and hands the
// image to the renderer's frame writer (PNG on a worker thread, optional
// ffmpeg video). Built only with the renderer (SIDCAR_HAVE_RENDER).
#ifndef SIDCAR_CLI_RUN_FRAMES_H
#define SIDCAR_CLI_RUN_FRAMES_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/sim.h"

typedef struct scRunFramesDef {
  const char *frames_dir; // DIR/frame_000000.png ..., or NULL
  const char *video;      // FILE.mp4 through ffmpeg, or NULL
  double fps;             // frames per second of simulated time
  int width, height;      // [px]
  const char *follow;     // link the camera follows, or NULL: fixed view
                          // framing the model as it stands at t = 0
  bool arrows;            // bushing forces as arrows
  bool ground;            // the run has a ground plane (at z = 0)
  double slope_rad;       // road slope for the ground
} scRunFramesDef;

typedef struct scRunFrames scRunFrames;

scRunFrames *sc_run_frames_create(const scRunFramesDef *def, const scSim *sim,
                                  scError *err);
// Renders and queues a frame if one is due at the simulation's time.
bool sc_run_frames_step(scRunFrames *f, const scSim *sim, scError *err);
// Waits for the writer; frees (NULL is fine). False with the first error.
bool sc_run_frames_close(scRunFrames *f, scError *err);
long sc_run_frames_count(const scRunFrames *f);

#endif
