// fxaa.c for AVX2 (compiled with its instruction set,
// render/CMakeLists.txt).
#define FXAA_KERNEL sc_render_fxaa_avx2
#include "fxaa.c"
