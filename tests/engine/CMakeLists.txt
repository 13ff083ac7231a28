# The engine layer (libm only): pressure model, torques, governor.
if(TARGET sidcar_engine)
  add_executable(engine_model_test engine_model_test.c)
  target_link_libraries(engine_model_test PRIVATE sidcar_engine)
  target_compile_options(engine_model_test PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME engine_model_test COMMAND engine_model_test)
endif()

# The powertrain mechanism on ODE (vehicles/powertrain.urdf).
if(TARGET sidcar_sim)
  function(sidcar_engine_sim_test name)
    add_executable(${name} ${name}.c)
    target_link_libraries(${name} PRIVATE sidcar_sim sidcar_engine)
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src/sim)
    target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      SIDCAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(NOT ARGN)
      add_test(NAME ${name} COMMAND ${name})
    endif()
  endfunction()
  sidcar_engine_sim_test(powertrain_test)
  # issue 13: the reduced engine equals the multibody one
  sidcar_engine_sim_test(reduced_engine_test)
  # acceptance 7: the golden engine_start run, reruns byte-identical
  add_test(NAME engine_golden
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine_golden.sh
            $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/engine_golden)
endif()
