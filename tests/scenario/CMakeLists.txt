# Scenario (YAML) input to `sidcar run` (src/sim/scenario.c).
set(_scn ${CMAKE_CURRENT_SOURCE_DIR})

# Every file in bad/ exits 2 with file:line and the message its first
# comment names, and leaves no output (vehicles/powertrain.urdf takes the
# engine's inputs).
add_test(NAME scenario_bad
  COMMAND bash ${_scn}/bad_corpus.sh $<TARGET_FILE:sidcar> ${_scn}/bad
          ${CMAKE_SOURCE_DIR}/vehicles/powertrain.urdf)

# libFuzzer target (clang; tests/scenario/fuzz.sh configures such a build).
# The parser's own sources, instrumented for the fuzzer's coverage (the
# rest of sidcar_sim, ODE included, is not needed).
if(SIDCAR_FUZZ)
  pkg_check_modules(SCN_YAML REQUIRED IMPORTED_TARGET yaml-0.1)
  add_executable(fuzz_scenario fuzz_scenario.c
    ${CMAKE_SOURCE_DIR}/src/sim/scenario.c
    ${CMAKE_SOURCE_DIR}/src/sim/yaml_doc.c
    ${CMAKE_SOURCE_DIR}/src/sim/time_table.c)
  target_include_directories(fuzz_scenario PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(fuzz_scenario PRIVATE sidcar_base PkgConfig::SCN_YAML
                        m)
  target_compile_options(fuzz_scenario PRIVATE ${SIDCAR_WARNINGS}
                         -fsanitize=fuzzer)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
endif()

# A 25 MB table: peak memory growth within 4x the file (not under the
# sanitizers, whose shadow memory would be counted).
if(NOT SIDCAR_SANITIZE)
  add_test(NAME scenario_memory
    COMMAND python3 ${_scn}/memory.py $<TARGET_FILE:sidcar>
            ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/memory)
endif()
