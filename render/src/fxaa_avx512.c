// fxaa.c for AVX-512 (compiled with its instruction set,
// render/CMakeLists.txt).
#define FXAA_KERNEL sc_render_fxaa_avx512
#include "fxaa.c"
