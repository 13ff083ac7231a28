# The installed package (cmake/install.cmake): installs the build into a
# temporary prefix, then builds and runs examples/ode_engine_mount.c against
# the prefix alone, through pkg-config and through find_package(sidcar).
if(TARGET sidcar_installed)
  add_test(NAME install_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
            ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/examples/ode_engine_mount.c
            ${CMAKE_CURRENT_BINARY_DIR}/work
            ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${PROJECT_VERSION})
  # cmake --install reads every installed file: after the build, never
  # beside a test that rebuilds.
  set_tests_properties(install_package PROPERTIES RUN_SERIAL TRUE)
endif()
