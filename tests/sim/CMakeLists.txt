# The simulation layer: ODE world from a model, settle, step, record.
if(TARGET sidcar_sim)
  add_executable(mount_rig_test mount_rig_test.c)
  target_link_libraries(mount_rig_test PRIVATE sidcar_sim)
  target_compile_options(mount_rig_test PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(mount_rig_test PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME mount_rig_test COMMAND mount_rig_test)

  add_executable(contact_test contact_test.c)
  target_link_libraries(contact_test PRIVATE sidcar_sim)
  target_compile_options(contact_test PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME contact_test COMMAND contact_test)

  add_executable(car_chassis_test car_chassis_test.c)
  target_link_libraries(car_chassis_test PRIVATE sidcar_sim)
  target_compile_options(car_chassis_test PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(car_chassis_test PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME car_chassis_test COMMAND car_chassis_test)

  foreach(t gear_test gear_car_test driveline_test tire_test clutch_test shaft_brake_test damper_test
          sid_offset_test vehicle_probe_test sim_inputs_test alloc_fault_test
          reduced_rotors_test)
    add_executable(${t} ${t}.c)
    target_link_libraries(${t} PRIVATE sidcar_sim)
    target_compile_options(${t} PRIVATE ${SIDCAR_WARNINGS})
    target_compile_definitions(${t} PRIVATE
      SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_test(NAME ${t} COMMAND ${t})
  endforeach()

  # The car's settle: its force residual and the snapshot it steps back to
  # (sim_internal.h).
  add_executable(settle_test settle_test.c)
  target_link_libraries(settle_test PRIVATE sidcar_sim)
  target_include_directories(settle_test PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
  target_compile_options(settle_test PRIVATE ${SIDCAR_WARNINGS})
  target_compile_definitions(settle_test PRIVATE
    SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME settle_test COMMAND settle_test)

  # A kind added from outside the library: one model file, one sim file,
  # one row (the register calls in its test).
  add_executable(toy_kind_test toy_kind/toy_kind_test.c
    toy_kind/toy_spring_model.c toy_kind/toy_spring_sim.c)
  target_link_libraries(toy_kind_test PRIVATE sidcar_sim)
  target_compile_options(toy_kind_test PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME toy_kind_test COMMAND toy_kind_test)

  add_test(NAME offset_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/offset_cli.sh $<TARGET_FILE:sidcar>
            ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/offset_cli)
  add_test(NAME run_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.sh $<TARGET_FILE:sidcar>
            ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/run_cli)
  if(SIDCAR_SANITIZE)
    # It makes a renderer (frames): Mesa's own leaks are suppressed as in
    # the render tests (tests/render/lsan-mesa.supp).
    set_tests_properties(run_cli PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/render/lsan-mesa.supp:print_suppressions=0")
  endif()
  # Issue 6 acceptance on vehicles/global_car.urdf: three startups, the
  # physics checked in their channels.csv (docs/global_car.md). Minutes
  # (far more under the sanitizers, whose round turns it off).
  option(SIDCAR_FULL_ACCEPTANCE
    "CTest global_car_test: the global car's full acceptance (minutes)" ON)
  if(SIDCAR_FULL_ACCEPTANCE)
    add_test(NAME global_car_test
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/global_car_test.py
              $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/global_car)
    set_tests_properties(global_car_test PROPERTIES TIMEOUT 1800)
    # Issue 12 acceptance 3 and 6: the vehicles' SID law in free multi-DOF
    # motion (the mount rig shaken and rolled, the powertrain idling),
    # about 30 s of CPU; first round only, like the car's acceptance.
    add_test(NAME free_motion_sid
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/free_motion_sid.py
              $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/free_motion_sid)
    set_tests_properties(free_motion_sid PROPERTIES TIMEOUT 900)
  endif()
  # A scenario's initial vehicle speed on the car (two settles: ~10 s, ~40 s
  # under the sanitizers, where sc_sim_roll's memory is checked too).
  add_test(NAME initial_speed
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/initial_speed.py
            $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/initial_speed)
  set_tests_properties(initial_speed PROPERTIES TIMEOUT 900)
  # Its first second (settle, engine start): static loads, finite values,
  # the engine idling; in every build, the sanitizers' stand-in for the
  # full acceptance.
  add_test(NAME global_car_smoke
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/global_car_smoke.py
            $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/global_car_smoke)
  set_tests_properties(global_car_smoke PROPERTIES TIMEOUT 1200)
endif()
