# Layer 3: the model and its URDF loader. C except urdf_loader.cpp, the
# thin adapter to urdfdom and TinyXML (urdfdom's own XML library).
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

option(SIDCAR_FUZZ
  "instrument the model layer for libFuzzer, build tests/urdf/fuzz_loader and tests/scenario/fuzz_scenario (clang)"
  OFF)

add_library(sidcar_model STATIC
  model.c model_load.c loader.c value.c inertia.c xml_tree.c
  urdf_check.c urdf_tree.c geom.c body.c
  ext.c ext_registered.c ext_sid.c ext_bushing.c ext_joint.c ext_crank_torque.c
  ext_engine.c ext_tire.c ext_clutch.c ext_damper.c
  ext_shaft.c ext_brake.c ext_rotors.c override.c
  urdf_loader.cpp)
target_include_directories(sidcar_model PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(sidcar_model
  PUBLIC sidcar_math sidcar_sid sidcar_tire sidcar_engine
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML)
# urdfdom's and TinyXML's headers are not ours: no warnings from them.
get_target_property(_urdf_inc PkgConfig::URDFDOM INTERFACE_INCLUDE_DIRECTORIES)
if(_urdf_inc)
  target_include_directories(sidcar_model SYSTEM PRIVATE ${_urdf_inc})
endif()
target_compile_options(sidcar_model PRIVATE ${SIDCAR_WARNINGS})
if(SIDCAR_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR
     NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SIDCAR_FUZZ needs clang (CC=clang CXX=clang++); "
                        "tests/urdf/fuzz.sh configures such a build")
  endif()
  target_compile_options(sidcar_model PRIVATE -fsanitize=fuzzer-no-link)
endif()
