# The sidcar program: one file per command.
add_executable(sidcar
  main.c options.c output_file.c gnuplot.c
  cmd_rig.c)
target_link_libraries(sidcar PRIVATE sidcar_sid sidcar_io)
target_compile_options(sidcar PRIVATE ${SIDCAR_WARNINGS})
