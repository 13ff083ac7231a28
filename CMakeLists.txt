cmake_minimum_required(VERSION 3.25)
project(sidcar VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(SIDCAR_WERROR "treat warnings as errors (CI)" OFF)
option(SIDCAR_SANITIZE "build with AddressSanitizer + UBSan" OFF)
set(SIDCAR_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "the project's read-only shared/ folder (reference data, urdf-zoo)")

# POSIX (getline, mkstemp, posix_spawn) and M_PI on top of strict C11.
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
set(SIDCAR_WARNINGS -Wall -Wextra -pedantic -Wmissing-prototypes
    -Wstrict-prototypes -Wshadow -Wvla)
if(SIDCAR_WERROR)
  list(APPEND SIDCAR_WARNINGS -Werror)
endif()
if(SIDCAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Layer 0: error messages (libc only).
add_library(sidcar_base STATIC src/base/error.c)
target_include_directories(sidcar_base PUBLIC include)
target_compile_options(sidcar_base PRIVATE ${SIDCAR_WARNINGS})

# Layer 1: the SID law and the rig analysis (libm only).
add_library(sidcar_sid STATIC src/sid/curve.c src/sid/sid.c src/sid/rig.c)
target_link_libraries(sidcar_sid PUBLIC sidcar_base m)
target_compile_options(sidcar_sid PRIVATE ${SIDCAR_WARNINGS})

# Input files: numeric tables with file:line errors.
add_library(sidcar_io STATIC src/io/table_file.c)
target_link_libraries(sidcar_io PUBLIC sidcar_base)
target_compile_options(sidcar_io PRIVATE ${SIDCAR_WARNINGS})

# The command-line program.
add_executable(sidcar
  src/cli/main.c src/cli/options.c src/cli/output_file.c src/cli/gnuplot.c
  src/cli/cmd_rig.c)
target_link_libraries(sidcar PRIVATE sidcar_sid sidcar_io)
target_compile_options(sidcar PRIVATE ${SIDCAR_WARNINGS})

add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
