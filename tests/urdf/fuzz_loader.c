// libFuzzer entry for the URDF loader (built with -DSIDCAR_FUZZ=ON by
// tests/urdf/fuzz.sh): any bytes must give a model or an error message,
// never a crash, a leak, a hang or undefined behaviour.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  // no package path: package:// meshes resolve nowhere; relative meshes
  // are looked up under a folder that does not exist
  scLoadOptions opt = {""};
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string((const char *)data, size,
                                         "fuzz.urdf", "/nonexistent", &opt,
                                         &err);
  if (!m) {
    // the message names the file
    if (strncmp(err.message, "fuzz.urdf", 9) != 0) abort();
    return 0;
  }
  // use what a simulation would use
  (void)sc_model_dof(m);
  (void)sc_model_blocks_run(m, &err);
  scPose *pose = malloc((size_t)m->nlink * sizeof *pose);
  if (pose) sc_model_link_poses_zero(m, pose);
  free(pose);
  for (int i = 0; i < m->nlink; ++i)
    if (sc_model_link_index(m, m->link[i].name) < 0) abort();
  sc_model_free(m);
  return 0;
}
