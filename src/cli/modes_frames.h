// Animation frames of each mode shape of `sidcar modes`: the model at its
// static equilibrium, every moving body displaced along the mode's shape
// by amplitude x sin(phase), drawn by the off-screen renderer (render/).
// Built only with the renderer (SIDCAR_HAVE_RENDER); without it --frames
// is refused.
#ifndef SIDCAR_CLI_MODES_FRAMES_H
#define SIDCAR_CLI_MODES_FRAMES_H

#include <stdbool.h>

#include "modes.h"
#include "sidcar/error.h"

typedef struct scModesFramesDef {
  const char *dir;       // DIR/mode_1/frame_000000.png, ...
  int width, height;     // [px]
  double amplitude;      // largest displacement of a shape's point [m]
  double cycles;         // cycles of each mode
  int frames_per_cycle;  // >= 2
} scModesFramesDef;

bool sc_modes_frames_write(const scModesFramesDef *def, const scModel *m,
                           const scSimOptions *sim, const scModesResult *r,
                           scError *err);

#endif
