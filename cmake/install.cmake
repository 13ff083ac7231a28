# cmake --install: the public headers, one static library (libsidcar.a,
# every layer's objects), the sidcar program, sidcar.pc and the CMake
# package (find_package(sidcar) -> sidcar::sidcar). Relocatable: the .pc
# and the config find the prefix from where they lie, so
# `cmake --install build --prefix P` works for any P.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_sidcar_parts sidcar_base sidcar_math sidcar_sid sidcar_tire
    sidcar_engine sidcar_io sidcar_fit sidcar_ode sidcar_model sidcar_sim)
set(SIDCAR_PC_MODULES ode urdfdom tinyxml yaml-0.1 cminpack hdf5)
set(SIDCAR_PC_LIBS "-lstdc++ -lm")
set(SIDCAR_HAVE_RENDER_PKG OFF)
if(TARGET sidcar_render)
  list(APPEND _sidcar_parts sidcar_render)
  list(APPEND SIDCAR_PC_MODULES osmesa libpng assimp libjpeg libdeflate libisal)
  set(SIDCAR_PC_LIBS "-lstdc++ -lm -pthread")
  set(SIDCAR_HAVE_RENDER_PKG ON)
endif()
set(_sidcar_objects)
foreach(_p IN LISTS _sidcar_parts)
  if(NOT TARGET ${_p})
    message(FATAL_ERROR "install.cmake: ${_p} is not built")
  endif()
  list(APPEND _sidcar_objects $<TARGET_OBJECTS:${_p}>)
endforeach()
add_library(sidcar_installed STATIC ${_sidcar_objects})
set_target_properties(sidcar_installed PROPERTIES OUTPUT_NAME sidcar
  ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/install-lib)

# A sanitized build's library needs the sanitizer runtimes in every program
# that links it: the package says so.
set(SIDCAR_PKG_LINK_OPTIONS "")
if(SIDCAR_SANITIZE)
  set(SIDCAR_PKG_LINK_OPTIONS "-fsanitize=address,undefined")
  set(SIDCAR_PC_LIBS "${SIDCAR_PC_LIBS} -fsanitize=address,undefined")
endif()
if(SIDCAR_FUZZ)
  set(SIDCAR_PKG_LINK_OPTIONS "${SIDCAR_PKG_LINK_OPTIONS};-fsanitize=fuzzer-no-link")
endif()
string(REPLACE ";" " " SIDCAR_PC_REQUIRES "${SIDCAR_PC_MODULES}")

file(GLOB _sidcar_headers ${CMAKE_SOURCE_DIR}/include/sidcar/*.h)
install(FILES ${_sidcar_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sidcar)
if(TARGET sidcar_render)
  install(FILES ${CMAKE_SOURCE_DIR}/render/include/sidcar/render.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sidcar)
endif()
install(TARGETS sidcar_installed ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS sidcar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(_pcdir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH SIDCAR_PC_TO_PREFIX /p/${_pcdir} /p)
string(REGEX REPLACE "/$" "" SIDCAR_PC_TO_PREFIX "${SIDCAR_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/sidcar.pc.in
  ${CMAKE_BINARY_DIR}/install-lib/sidcar.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/install-lib/sidcar.pc DESTINATION ${_pcdir})

set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/sidcar)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/sidcarConfig.cmake.in
  ${CMAKE_BINARY_DIR}/install-lib/sidcarConfig.cmake
  INSTALL_DESTINATION ${_cmakedir}
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(
  ${CMAKE_BINARY_DIR}/install-lib/sidcarConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/install-lib/sidcarConfig.cmake
  ${CMAKE_BINARY_DIR}/install-lib/sidcarConfigVersion.cmake
  DESTINATION ${_cmakedir})
