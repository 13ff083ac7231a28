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
endif()
# sidcar render: the off-screen renderer (render/), when it is built.
if(TARGET sidcar_render)
  target_sources(sidcar PRIVATE cmd_render.c run_frames.c)
  target_link_libraries(sidcar PRIVATE sidcar_render)
  target_compile_definitions(sidcar PRIVATE SIDCAR_HAVE_RENDER=1)
endif()
