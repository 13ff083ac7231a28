# Benchmarks: built with the project, run by hand (tools/bench.sh), never
# timed in tests. Each prints ratios against a baseline from the same run.
add_executable(sid_channel_bench sid_channel_bench.c)
target_link_libraries(sid_channel_bench PRIVATE sidcar_sid)
target_compile_options(sid_channel_bench PRIVATE ${SIDCAR_WARNINGS})

# SID force elements on ODE against ODE's step alone (needs sidcar_ode).
if(TARGET sidcar_ode)
  add_executable(ode_elements_bench ode_elements_bench.c)
  target_link_libraries(ode_elements_bench PRIVATE sidcar_ode)
  target_compile_options(ode_elements_bench PRIVATE ${SIDCAR_WARNINGS})
endif()

# The off-screen renderer: ms per frame to render and to encode, and a frame
# loop with the writer's worker against rendering only (needs sidcar_render).
if(TARGET sidcar_render)
  add_executable(render_bench render_bench.c)
  target_link_libraries(render_bench PRIVATE sidcar_render)
  target_include_directories(render_bench PRIVATE
    ${PROJECT_SOURCE_DIR}/tests/render)
  target_compile_options(render_bench PRIVATE ${SIDCAR_WARNINGS})
endif()

# Merged fixed joints against ODE fixed joints (why the loader merges).
if(TARGET sidcar_ode)
  add_executable(fixed_joint_bench fixed_joint_bench.c)
  target_link_libraries(fixed_joint_bench PRIVATE sidcar_ode m)
  target_compile_options(fixed_joint_bench PRIVATE ${SIDCAR_WARNINGS})
endif()

# engine_start on vehicles/powertrain.urdf: real-time factor, the split of
# time, dWorldStep against dWorldQuickStep (needs sidcar_sim).
if(TARGET sidcar_sim)
  add_executable(engine_start_bench engine_start_bench.c)
  target_link_libraries(engine_start_bench PRIVATE sidcar_sim)
  target_include_directories(engine_start_bench PRIVATE
    ${PROJECT_SOURCE_DIR}/src/sim)
  target_compile_options(engine_start_bench PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(engine_start_bench PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# The driveline run-up's real-time factor (needs sidcar_sim).
if(TARGET sidcar_sim)
  add_executable(driveline_bench driveline_bench.c)
  target_link_libraries(driveline_bench PRIVATE sidcar_sim)
  target_compile_options(driveline_bench PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(driveline_bench PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# startup_flat on vehicles/global_car.urdf: real-time factor, the split of
# time, SID against linear spring-dampers, the CLI's job spawned (the
# built sidcar), issue 13's baselines (needs sidcar_sim). MuJoCo (Debian
# libmujoco-dev) is a benchmark-only dependency: found here by its header
# and library (its CMake package wants OpenGL and libqhull's headers it
# does not use); without it the bench says its baseline is missing.
option(SIDCAR_BENCH_MUJOCO "time MuJoCo's baseline in global_car_bench" ON)
if(TARGET sidcar_sim)
  add_executable(global_car_bench global_car_bench.c baselines.c cli_job.c
                 recording_timing.c)
  target_link_libraries(global_car_bench PRIVATE sidcar_sim)
  target_include_directories(global_car_bench PRIVATE
    ${PROJECT_SOURCE_DIR}/src/sim)
  target_compile_options(global_car_bench PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(global_car_bench PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SIDCAR_CLI="$<TARGET_FILE:sidcar>")
  add_dependencies(global_car_bench sidcar)
  if(SIDCAR_BENCH_MUJOCO)
    find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
    find_library(MUJOCO_LIBRARY mujoco)
  endif()
  if(SIDCAR_BENCH_MUJOCO AND MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
    target_include_directories(global_car_bench SYSTEM PRIVATE
      ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(global_car_bench PRIVATE ${MUJOCO_LIBRARY})
    target_compile_definitions(global_car_bench PRIVATE SIDCAR_HAVE_MUJOCO=1)
  else()
    message(STATUS "global_car_bench: no MuJoCo (libmujoco-dev): its "
                   "baseline is left out")
  endif()
endif()

# The recorder alone on the car's states: us a row of CSV and of HDF5, and
# their finish (needs sidcar_sim).
if(TARGET sidcar_sim)
  add_executable(recorder_bench recorder_bench.c recording_timing.c)
  target_link_libraries(recorder_bench PRIVATE sidcar_sim)
  target_compile_options(recorder_bench PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(recorder_bench PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
