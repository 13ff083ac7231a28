// The ground's pixel kernel for SSE2 (ground_row.h; compiled with its
// instruction set, render/CMakeLists.txt).
#define GROUND_ROW sc_render_ground_row_sse2
#include "ground_row.h"
