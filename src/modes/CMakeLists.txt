# Rigid-body modes about the static equilibrium: the simulator's step
# linearised (src/sim/linearise.c), the eigenproblem by LAPACK (LAPACKE).
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
add_library(sidcar_modes STATIC modes.c)
target_include_directories(sidcar_modes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sidcar_modes PUBLIC sidcar_sim PRIVATE PkgConfig::LAPACKE)
target_compile_options(sidcar_modes PRIVATE ${SIDCAR_WARNINGS})
