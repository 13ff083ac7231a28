cmake_minimum_required(VERSION 3.25)
project(sidcar VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# C++ only in the thin urdfdom adapter.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(SIDCAR_WERROR "treat warnings as errors (CI)" OFF)
option(SIDCAR_SANITIZE "build with AddressSanitizer + UBSan" OFF)
set(SIDCAR_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "the project's read-only shared/ folder (reference data, urdf-zoo)")

# POSIX (getline, mkstemp, posix_spawn) and M_PI on top of strict C11.
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
set(SIDCAR_WARNINGS -Wall -Wextra -pedantic -Wshadow -Wvla
    $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes -Wstrict-prototypes>)
if(SIDCAR_WERROR)
  list(APPEND SIDCAR_WARNINGS -Werror)
endif()
if(SIDCAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Layer 0: error messages (libc only).
add_library(sidcar_base STATIC src/base/error.c src/base/alloc.c)
target_include_directories(sidcar_base PUBLIC include)
target_compile_options(sidcar_base PRIVATE ${SIDCAR_WARNINGS})

# The math layer: scPose and quaternions (include/sidcar/pose.h), three-
# vectors (include/sidcar/vec3.h), shared by the ODE elements, the model and
# the renderer (libm only).
add_library(sidcar_math STATIC src/math/pose.c)
target_include_directories(sidcar_math PUBLIC include)
target_link_libraries(sidcar_math PUBLIC m)
target_compile_options(sidcar_math PRIVATE ${SIDCAR_WARNINGS})

# Layer 1: the SID law and the rig analysis (libm only).
add_library(sidcar_sid STATIC src/sid/curve.c src/sid/sid.c src/sid/ladder.c
  src/sid/rig.c)
target_link_libraries(sidcar_sid PUBLIC sidcar_base m)
target_compile_options(sidcar_sid PRIVATE ${SIDCAR_WARNINGS})

# The tire law: Magic Formula with relaxation states (libm).
add_subdirectory(src/tire)

# The engine layer: cylinder pressure, friction, starter, governor (libm).
if(EXISTS ${CMAKE_SOURCE_DIR}/src/engine/CMakeLists.txt)
  add_subdirectory(src/engine)
endif()

# Input files: numeric tables with file:line errors; output files whole or
# not at all, CSV and HDF5 (the C API of libhdf5, Debian libhdf5-dev).
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(sidcar_io STATIC src/io/table_file.c src/io/output_file.c
  src/io/format_g9.c src/io/file_hash.c
  src/io/mesh_file.c src/io/hdf5_writer.c)
target_link_libraries(sidcar_io PUBLIC sidcar_base m PRIVATE HDF5::HDF5)
target_compile_options(sidcar_io PRIVATE ${SIDCAR_WARNINGS})

find_package(PkgConfig REQUIRED)

# SID parameters from measured data (include/sidcar/fit.h): least squares
# through the rig, MINPACK's Levenberg-Marquardt from Debian's cminpack.
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)
add_library(sidcar_fit STATIC src/fit/fit.c src/fit/fit_params.c
  src/fit/fit_start.c src/fit/fit_residual.c src/fit/fit_interval.c)
target_link_libraries(sidcar_fit PUBLIC sidcar_sid PRIVATE PkgConfig::CMINPACK)
target_compile_options(sidcar_fit PRIVATE ${SIDCAR_WARNINGS})

# Layer 2: SID force elements on ODE (the plugin face).
if(EXISTS ${CMAKE_SOURCE_DIR}/src/ode/CMakeLists.txt)
  add_subdirectory(src/ode)
endif()
# Layer 3: the model and its URDF loader (urdfdom through a C++ adapter).
if(EXISTS ${CMAKE_SOURCE_DIR}/src/model/CMakeLists.txt)
  add_subdirectory(src/model)
endif()
# Layer 4: the simulation (world from model, step loop, recorder).
if(EXISTS ${CMAKE_SOURCE_DIR}/src/sim/CMakeLists.txt AND TARGET sidcar_ode
   AND TARGET sidcar_model)
  add_subdirectory(src/sim)
endif()
# Modes about the static equilibrium (LAPACK): used by the CLI only.
if(TARGET sidcar_sim)
  add_subdirectory(src/modes)
endif()
# The off-screen renderer (OSMesa, PNG); the core does not depend on it.
if(EXISTS ${CMAKE_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

# The command-line program.
add_subdirectory(src/cli)

# cmake --install: headers, libsidcar.a, the program, sidcar.pc and the
# CMake package (cmake/install.cmake; README "Installing").
if(TARGET sidcar_sim)
  include(cmake/install.cmake)
endif()

add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
