# The sidcar program: one file per command.
add_executable(sidcar
  main.c options.c gnuplot.c
  cmd_rig.c cmd_fit.c)
target_link_libraries(sidcar PRIVATE sidcar_sid sidcar_fit sidcar_io)
target_compile_options(sidcar PRIVATE ${SIDCAR_WARNINGS})
# sidcar --version: the project's version (CMakeLists.txt project()).
target_compile_definitions(sidcar PRIVATE SIDCAR_VERSION="${PROJECT_VERSION}")
# build/sidcar, where the README and tools/ expect it.
set_target_properties(sidcar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# sidcar check: the URDF loader's validation and summary.
target_sources(sidcar PRIVATE cmd_check.c cli_model.c overrides.c)
target_link_libraries(sidcar PRIVATE sidcar_model)
# sidcar run needs the simulation layer (ODE elements + model loader).
if(TARGET sidcar_sim)
  target_sources(sidcar PRIVATE cmd_run.c)
  target_link_libraries(sidcar PRIVATE sidcar_sim)
  target_compile_definitions(sidcar PRIVATE SIDCAR_HAVE_SIM=1)
  # sidcar sweep: points as child runs, here or on Slurm; summaries read
  # with json-c, the sensitivities' least squares by LAPACK (dgelsy).
  pkg_check_modules(JSONC REQUIRED IMPORTED_TARGET json-c)
  pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
  target_sources(sidcar PRIVATE cmd_sweep.c sweep_spec.c sweep_point.c
    sweep_table.c sweep_slurm.c)
  target_link_libraries(sidcar PRIVATE PkgConfig::JSONC PkgConfig::LAPACKE)
endif()
# sidcar render: the off-screen renderer (render/), when it is built.
if(TARGET sidcar_render)
  target_sources(sidcar PRIVATE cmd_render.c run_frames.c)
  target_link_libraries(sidcar PRIVATE sidcar_render)
  target_compile_definitions(sidcar PRIVATE SIDCAR_HAVE_RENDER=1)
endif()
# sidcar modes: the modes about the static equilibrium (src/modes, LAPACK).
if(TARGET sidcar_modes)
  target_sources(sidcar PRIVATE cmd_modes.c modes_frames.c)
  target_link_libraries(sidcar PRIVATE sidcar_modes)
  target_compile_definitions(sidcar PRIVATE SIDCAR_HAVE_MODES=1)
endif()
