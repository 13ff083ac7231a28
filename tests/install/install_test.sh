#!/usr/bin/env bash
# The installed package: `cmake --install BUILD --prefix P` into a fresh P,
# then examples/ode_engine_mount.c is built and run twice against P alone:
#   1. cc ode_engine_mount.c $(PKG_CONFIG_PATH=P/lib/pkgconfig pkg-config
#      --cflags --libs sidcar)
#   2. a two-line CMake project: find_package(sidcar) + sidcar::sidcar, with
#      CMAKE_PREFIX_PATH=P (no package registry, nothing from the build tree)
# Both must build and the program must exit 0. The example is copied away
# from the source tree first, so no include path of the tree can serve it,
# and no installed file may name the source or the build tree.
#
# usage: install_test.sh BUILD_DIR EXAMPLE.c WORK_DIR CC CXX VERSION
set -u
if [ $# -ne 6 ]; then
  echo "usage: $0 BUILD_DIR EXAMPLE.c WORK_DIR CC CXX VERSION" >&2
  exit 2
fi
build=$(cd "$1" && pwd) example=$2 work=$3 cc=$4 cxx=$5 version=$6
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }
finish() { echo "$passed passed, $failed failed"; [ $failed -eq 0 ]; exit; }

rm -rf -- "$work"
mkdir -p "$work/app" || exit 2
prefix=$work/prefix
cp -- "$example" "$work/app/main.c" || exit 2

if cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1; then
  ok "cmake --install into $prefix"
else
  bad "cmake --install: $(tail -n 5 "$work/install.log")"
  finish
fi
for f in include/sidcar/ode_sid.h include/sidcar/sid.h include/sidcar/model.h \
         include/sidcar/run.h bin/sidcar lib/pkgconfig/sidcar.pc \
         lib/cmake/sidcar/sidcarConfig.cmake lib/libsidcar.a; do
  if [ -e "$prefix/$f" ]; then ok "installed $f"; else bad "not installed: $f"; fi
done
if [ -e "$build/render/libsidcar_render.a" ]; then
  if [ -e "$prefix/include/sidcar/render.h" ]; then ok "installed render.h"
  else bad "the renderer is built but render.h is not installed"; fi
fi
# every public header of the tree is installed
for h in "$src"/include/sidcar/*.h; do
  [ -e "$prefix/include/sidcar/$(basename "$h")" ] ||
    bad "public header $(basename "$h") is not installed"
done
# relocatable: nothing installed names the source or the build tree
if grep -rlF -e "$src" -e "$build" "$prefix/lib/pkgconfig" "$prefix/lib/cmake" \
     >"$work/leaks" 2>/dev/null; then
  bad "installed files name the source or build tree: $(cat "$work/leaks")"
else
  ok "sidcar.pc and the CMake package name neither the source nor the build tree"
fi
out=$("$prefix/bin/sidcar" --version 2>&1)
if [ "$out" = "sidcar $version" ]; then ok "installed sidcar --version: $out"
else bad "installed sidcar --version: '$out', expected 'sidcar $version'"; fi

# 1. pkg-config
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
unset PKG_CONFIG_LIBDIR CMAKE_PREFIX_PATH CPATH C_INCLUDE_PATH LIBRARY_PATH
pcv=$(pkg-config --modversion sidcar 2>&1)
if [ "$pcv" = "$version" ]; then ok "pkg-config --modversion sidcar: $pcv"
else bad "pkg-config --modversion sidcar: '$pcv', expected $version"; fi
flags=$(pkg-config --cflags --libs sidcar 2>"$work/pc.err")
if [ $? -ne 0 ]; then
  bad "pkg-config --cflags --libs sidcar: $(cat "$work/pc.err")"
else
  # (the prefix lies in the build tree: its own paths are fine)
  case " ${flags//"$work"/WORK} " in
    *"$src"*|*"$build"*) bad "pkg-config flags name the tree: $flags" ;;
    *) ok "pkg-config flags name only the prefix and the system" ;;
  esac
  # shellcheck disable=SC2086
  if (cd "$work/app" && "$cc" -std=c11 main.c -o main_pc $flags) \
       >"$work/pc_build.log" 2>&1; then
    ok "cc main.c \$(pkg-config --cflags --libs sidcar)"
    if "$work/app/main_pc" >"$work/pc_run.log" 2>&1; then
      ok "pkg-config build runs: $(tail -n 1 "$work/pc_run.log")"
    else
      bad "pkg-config build exits $?: $(tail -n 3 "$work/pc_run.log")"
    fi
  else
    bad "cc with pkg-config flags ($flags): $(tail -n 10 "$work/pc_build.log")"
  fi
fi

# 1b. with the renderer built: a program that draws nothing but encodes a
# PNG through it (its PNG compressor is a dependency of the library, which
# the installed package must name: a missing one fails the link)
if [ -e "$build/render/libsidcar_render.a" ] && [ -n "${flags:-}" ]; then
  cat >"$work/app/png.c" <<'PNG'
#include <stdio.h>
#include <string.h>
#include "sidcar/render.h"
int main(int argc, char **argv) {
  unsigned char rgb[4 * 3 * 3];
  memset(rgb, 200, sizeof rgb);
  scPngSettings st = sc_png_default_settings();
  scError err = {{0}};
  if (argc < 2 || !sc_png_write(argv[1], rgb, 4, 3, 12, &st, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  puts("png written");
  return 0;
}
PNG
  # shellcheck disable=SC2086
  if (cd "$work/app" && "$cc" -std=c11 png.c -o png_pc $flags) \
       >"$work/png_build.log" 2>&1 &&
     "$work/app/png_pc" "$work/app/out.png" >"$work/png_run.log" 2>&1 &&
     [ -s "$work/app/out.png" ]; then
    ok "a renderer program (a PNG) builds and runs with pkg-config's flags"
  else
    bad "renderer program with pkg-config flags: $(tail -n 10 "$work/png_build.log" "$work/png_run.log" 2>/dev/null)"
  fi
fi

# 2. find_package(sidcar)
cat >"$work/app/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.25)
project(mount_app C CXX)
find_package(sidcar REQUIRED)
add_executable(main main.c)
target_link_libraries(main PRIVATE sidcar::sidcar)
file(WRITE ${CMAKE_BINARY_DIR}/sidcar_dir.txt "${sidcar_DIR}")
CM
if cmake -S "$work/app" -B "$work/app/build" -DCMAKE_PREFIX_PATH="$prefix" \
     -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
     -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE=Release \
     >"$work/cm_configure.log" 2>&1 &&
   cmake --build "$work/app/build" >"$work/cm_build.log" 2>&1; then
  dir=$(cat "$work/app/build/sidcar_dir.txt")
  case "$dir" in
    "$prefix"/*) ok "find_package(sidcar) found $dir" ;;
    *) bad "find_package(sidcar) found $dir, not under $prefix" ;;
  esac
  if cat "$work/app/build/CMakeFiles/main.dir/flags.make" \
         "$work/app/build/CMakeFiles/main.dir/link.txt" |
       sed "s|$work|WORK|g" | grep -qF -e "$src" -e "$build"; then
    bad "the CMake build uses the source or build tree"
  else
    ok "the CMake build uses the prefix only"
  fi
  if "$work/app/build/main" >"$work/cm_run.log" 2>&1; then
    ok "find_package build runs: $(tail -n 1 "$work/cm_run.log")"
  else
    bad "find_package build exits $?: $(tail -n 3 "$work/cm_run.log")"
  fi
else
  bad "find_package(sidcar) project: $(tail -n 15 "$work/cm_configure.log" "$work/cm_build.log" 2>/dev/null)"
fi
finish
