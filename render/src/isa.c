// The instruction sets the CPU has, for the kernels built for several
// (ground_row_*.c, fxaa_*.c; render/CMakeLists.txt): the same IEEE
// operations in each, so each gives the same bytes.
#include "render_internal.h"

bool sc_render_isa_has(int isa) {
  switch (isa) {
  case SC_ISA_SSE2:
    return true;
#ifdef SIDCAR_RENDER_X86
  case SC_ISA_AVX2:
    return __builtin_cpu_supports("avx2");
  case SC_ISA_AVX512:
    return __builtin_cpu_supports("avx512f") &&
           __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512bw");
#endif
  default:
    return false;
  }
}

int sc_render_isa_best(void) {
  return sc_render_isa_has(SC_ISA_AVX512) ? SC_ISA_AVX512
         : sc_render_isa_has(SC_ISA_AVX2) ? SC_ISA_AVX2
                                          : SC_ISA_SSE2;
}

void sc_render_fxaa(const unsigned char *in, unsigned char *out,
                    unsigned char *luma, bool luma_ready,
                    const unsigned char *layer, int w, int h, size_t stride,
                    int x0, int y0, int x1, int y1) {
  sc_render_fxaa_isa(in, out, luma, luma_ready, layer, w, h, stride, x0, y0,
                     x1, y1, SC_ISA_BEST);
}

bool sc_render_fxaa_isa(const unsigned char *in, unsigned char *out,
                        unsigned char *luma, bool luma_ready,
                        const unsigned char *layer, int w, int h,
                        size_t stride, int x0, int y0, int x1, int y1,
                        int isa) {
  if (isa == SC_ISA_BEST)
    isa = sc_render_isa_best();
  if (!sc_render_isa_has(isa))
    return false;
#ifdef SIDCAR_RENDER_X86
  if (isa == SC_ISA_AVX512) {
    sc_render_fxaa_avx512(in, out, luma, luma_ready, layer, w, h, stride, x0,
                          y0, x1, y1);
    return true;
  }
  if (isa == SC_ISA_AVX2) {
    sc_render_fxaa_avx2(in, out, luma, luma_ready, layer, w, h, stride, x0, y0,
                        x1, y1);
    return true;
  }
#endif
  sc_render_fxaa_sse2(in, out, luma, luma_ready, layer, w, h, stride, x0, y0,
                      x1, y1);
  return true;
}
