# The command-line program (src/cli).

# Bad input to sidcar rig: exit 2, a message naming file:line or option,
# and no output file left behind.
add_test(NAME rig_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_bad_input.sh
          $<TARGET_FILE:sidcar> ${CMAKE_CURRENT_BINARY_DIR}/rig_bad_input)
# --help of every command documents every option with a default.
add_test(NAME cli_help
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help.sh $<TARGET_FILE:sidcar>
          ${PROJECT_VERSION})
# Faults and bad input (issue 15): special output files, extreme inputs,
# bad YAML and URDF structure, non-finite results.
add_test(NAME cli_faults
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/faults)
# SIGINT / SIGTERM during a run (issue 15 item 3).
add_test(NAME cli_interrupt
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/interrupt)
# The run path with mutated numbers in small models (issue 15): no signal,
# no hang, no ODE assertion; exit 2 names file:line, exit 1 what diverged.
add_test(NAME cli_run_fuzz
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/run_fuzz)
set_tests_properties(cli_run_fuzz PROPERTIES TIMEOUT 600)
# SIGINT / SIGTERM at 20 seeded moments, half in the settle, half in the
# run (issue 15).
add_test(NAME cli_interrupt_random
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_random.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/interrupt_random)
# --set NAME=VALUE on run and check (issue 17): the value set is the value
# written (byte-identical to an edited copy), bad names and values exit 2.
add_test(NAME cli_set
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/set.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/set)
# sidcar run --format hdf5 read back with h5py (issue 16): against the CSV
# of the same run, byte-identical, --channels, interrupted, diverged,
# special files. h5py is Debian's python3-h5py: the system's python3.
find_program(SIDCAR_SYSTEM_PYTHON3 python3 PATHS /usr/bin /bin
             NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli_hdf5
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hdf5.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/hdf5 ${SIDCAR_SYSTEM_PYTHON3})
# --save-state / --initial-state (issues 13, 17): a run from a saved state
# is byte-identical to one that settled itself; foreign, truncated and
# corrupt states exit 2 naming --initial-state. The global car's case (5 s
# here, far more under the sanitizers) goes with its full acceptance.
if(NOT DEFINED SIDCAR_FULL_ACCEPTANCE OR SIDCAR_FULL_ACCEPTANCE)
  set(state_car car)
else()
  set(state_car no-car)
endif()
add_test(NAME cli_state
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/state.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/state ${state_car})
