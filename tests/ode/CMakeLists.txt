# The ODE force elements (src/ode): rotation math, the bushing, SID on a
# joint axis, the registry, the engine, and the physics they must show on
# ODE.
function(sidcar_ode_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE sidcar_ode)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests
                                             ${CMAKE_SOURCE_DIR}/src/ode)
  target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

sidcar_ode_test(ode_rotation_test)
sidcar_ode_test(ode_free_decay_test)
sidcar_ode_test(ode_forced_response_test)
sidcar_ode_test(ode_free_motion_test)
sidcar_ode_test(ode_bushing_test)
sidcar_ode_test(ode_axis_sid_test)
sidcar_ode_test(ode_tire_test)
sidcar_ode_test(ode_clutch_test)
sidcar_ode_test(ode_slider_rate_test)
sidcar_ode_test(ode_damper_test)
sidcar_ode_test(ode_shaft_test)
sidcar_ode_test(ode_engine_test)

# The plugin face from a user's side: an ordinary ODE program with a SID
# engine mount added (examples/). It exits 0 when the mount carries the
# block's weight within 1% after 2 s.
add_executable(ode_engine_mount ${CMAKE_SOURCE_DIR}/examples/ode_engine_mount.c)
target_link_libraries(ode_engine_mount PRIVATE sidcar_ode)
target_compile_options(ode_engine_mount PRIVATE ${SIDCAR_WARNINGS})
add_test(NAME ode_engine_mount_example COMMAND ode_engine_mount)
