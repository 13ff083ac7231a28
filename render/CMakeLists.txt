# The off-screen renderer (docs/render.md): OSMesa on Mesa's llvmpipe (no
# display, no GPU) and libpng. Its own library; the core does not depend on
# it. It links libOSMesa and NOT libGL as well: with both in one process,
# frames come out black with no GL error (tests/render checks with ldd).
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(LIBPNG IMPORTED_TARGET GLOBAL libpng)  # tests decode PNGs
# Mesh files through assimp (its C API), their PNG and JPEG textures.
pkg_check_modules(ASSIMP IMPORTED_TARGET assimp)
pkg_check_modules(LIBJPEG IMPORTED_TARGET libjpeg)
# The frames' PNG data compressed by ISA-L's igzip (3x faster than
# libdeflate on rendered frames) or libdeflate (faster than zlib).
pkg_check_modules(LIBDEFLATE IMPORTED_TARGET libdeflate)
pkg_check_modules(LIBISAL IMPORTED_TARGET libisal)
if(NOT OSMESA_FOUND OR NOT LIBPNG_FOUND OR NOT ASSIMP_FOUND OR
   NOT LIBJPEG_FOUND OR NOT LIBDEFLATE_FOUND OR NOT LIBISAL_FOUND)
  message(WARNING "sidcar_render is not built: it needs OSMesa, libpng, "
                  "assimp, libjpeg, libdeflate and ISA-L (Debian: "
                  "libosmesa6-dev libpng-dev libassimp-dev libjpeg-dev "
                  "libdeflate-dev libisal-dev)")
  return()
endif()
find_package(Threads REQUIRED)

add_library(sidcar_render STATIC
  src/renderer.c src/camera.c src/shapes.c src/font.c
  src/drawing.c src/fxaa.c src/isa.c src/ground.c src/ground_row_sse2.c src/png_write.c
  src/frame_writer.c src/mesh_assimp.c)
target_include_directories(sidcar_render PUBLIC include PRIVATE src)
target_link_libraries(sidcar_render
  PUBLIC sidcar_base sidcar_math sidcar_io
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBPNG PkgConfig::ASSIMP
          PkgConfig::LIBJPEG PkgConfig::LIBDEFLATE PkgConfig::LIBISAL
          Threads::Threads m)
target_compile_options(sidcar_render PRIVATE ${SIDCAR_WARNINGS})
# The ground's pixel kernel (src/ground_row.h), vectorised: it needs
# -fno-trapping-math to turn its selections into blends, and
# -ffinite-math-only -fno-signed-zeros its clamps into min and max (no
# result changes: the file says why), and is built for AVX2 and AVX-512
# besides the baseline on x86-64, picked at run time; no contraction into
# fused multiply-adds, so that all three give the same bytes.
set(_ground_flags -fno-trapping-math -ffinite-math-only -fno-signed-zeros
                  -ffp-contract=off)
set_source_files_properties(src/ground_row_sse2.c PROPERTIES
  COMPILE_OPTIONS "${_ground_flags}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND
   CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(sidcar_render PRIVATE src/ground_row_avx2.c
                                       src/ground_row_avx512.c
                                       src/fxaa_avx2.c src/fxaa_avx512.c)
  target_compile_definitions(sidcar_render PRIVATE SIDCAR_RENDER_X86=1)
  # fxaa.c built for them too (fxaa_avx2.c, fxaa_avx512.c include it):
  # its float code with no contraction, so the same bytes.
  set(_avx512 -mavx512f -mavx512vl -mavx512dq -mavx512bw)
  set_source_files_properties(src/fxaa_avx2.c PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;-mavx2")
  set_source_files_properties(src/fxaa_avx512.c PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;${_avx512}")
  set_source_files_properties(src/ground_row_avx2.c PROPERTIES
    COMPILE_OPTIONS "${_ground_flags};-mavx2")
  set_source_files_properties(src/ground_row_avx512.c PROPERTIES
    COMPILE_OPTIONS
    "${_ground_flags};-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mprefer-vector-width=512")
endif()
