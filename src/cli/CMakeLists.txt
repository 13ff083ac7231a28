# The sidcar program: one file per command.
add_executable(sidcar
  main.c options.c gnuplot.c
  cmd_rig.c)
target_link_libraries(sidcar PRIVATE sidcar_sid sidcar_io)
target_compile_options(sidcar PRIVATE ${SIDCAR_WARNINGS})
# sidcar run needs the simulation layer (ODE elements + model loader).
if(TARGET sidcar_sim)
  target_sources(sidcar PRIVATE cmd_run.c)
  target_link_libraries(sidcar PRIVATE sidcar_sim)
  target_compile_definitions(sidcar PRIVATE SIDCAR_HAVE_SIM=1)
endif()
