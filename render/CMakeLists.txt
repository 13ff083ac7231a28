# The off-screen renderer (docs/render.md): OSMesa on Mesa's llvmpipe (no
# display, no GPU) and libpng. Its own library; the core does not depend on
# it. It links libOSMesa and NOT libGL as well: with both in one process,
# frames come out black with no GL error (tests/render checks with ldd).
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(LIBPNG IMPORTED_TARGET GLOBAL libpng)  # tests decode PNGs
# Mesh files through assimp (its C API), their PNG and JPEG textures.
pkg_check_modules(ASSIMP IMPORTED_TARGET assimp)
pkg_check_modules(LIBJPEG IMPORTED_TARGET libjpeg)
# The frames' PNG data compressed by libdeflate (faster than zlib).
pkg_check_modules(LIBDEFLATE IMPORTED_TARGET libdeflate)
if(NOT OSMESA_FOUND OR NOT LIBPNG_FOUND OR NOT ASSIMP_FOUND OR
   NOT LIBJPEG_FOUND OR NOT LIBDEFLATE_FOUND)
  message(WARNING "sidcar_render is not built: it needs OSMesa, libpng, "
                  "assimp, libjpeg and libdeflate (Debian: libosmesa6-dev "
                  "libpng-dev libassimp-dev libjpeg-dev libdeflate-dev)")
  return()
endif()
find_package(Threads REQUIRED)

add_library(sidcar_render STATIC
  src/renderer.c src/camera.c src/shapes.c src/font.c
  src/fxaa.c src/png_write.c src/frame_writer.c src/mesh_assimp.c)
target_include_directories(sidcar_render PUBLIC include PRIVATE src)
target_link_libraries(sidcar_render
  PUBLIC sidcar_base sidcar_math sidcar_io
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBPNG PkgConfig::ASSIMP
          PkgConfig::LIBJPEG PkgConfig::LIBDEFLATE Threads::Threads m)
target_compile_options(sidcar_render PRIVATE ${SIDCAR_WARNINGS})
