// The ground's pixel kernel for AVX-512 (ground_row.h; compiled with its
// instruction set, render/CMakeLists.txt).
#define GROUND_ROW sc_render_ground_row_avx512
#include "ground_row.h"
