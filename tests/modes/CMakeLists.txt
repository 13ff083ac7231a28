# sidcar modes (src/modes, docs/modes.md): against eigen-solutions and
# free responses computed in the tests (Debian's python3 with
# python3-numpy), and its bad input.
if(TARGET sidcar_modes)
  # Debian's interpreter, whose numpy is python3-numpy (not one on PATH)
  find_program(SIDCAR_SYSTEM_PYTHON3 python3 PATHS /usr/bin /bin
               NO_DEFAULT_PATH)
  add_test(NAME modes_test
    COMMAND ${SIDCAR_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/modes_test.py
            $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/modes_test)
  add_test(NAME modes_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modes_cli.sh
            $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/modes_cli)
  # The global car's powertrain on its mounts and its body's bounce and
  # pitch against two free responses (five settles of the car: about 30 s,
  # 70 s on a loaded 2-core machine): in the first round only, with the car's
  # other full acceptance.
  if(SIDCAR_FULL_ACCEPTANCE)
    add_test(NAME modes_global_car
      COMMAND ${SIDCAR_SYSTEM_PYTHON3}
              ${CMAKE_CURRENT_SOURCE_DIR}/modes_global_car.py
              $<TARGET_FILE:sidcar> ${CMAKE_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/modes_global_car)
  endif()
  if(SIDCAR_SANITIZE)
    # --frames makes a renderer: Mesa's own leaks are suppressed as in the
    # render tests (tests/render/lsan-mesa.supp).
    set_tests_properties(modes_cli PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/render/lsan-mesa.supp:print_suppressions=0")
  endif()
endif()
