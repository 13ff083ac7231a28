# The URDF loader and `sidcar check`.
set(_urdf ${CMAKE_CURRENT_SOURCE_DIR})

# The library on tests/urdf/good and on inline models.
add_executable(model_load_test model_load_test.c)
target_link_libraries(model_load_test PRIVATE sidcar_model)
target_compile_options(model_load_test PRIVATE ${SIDCAR_WARNINGS})
target_include_directories(model_load_test PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(model_load_test PRIVATE
  SIDCAR_URDF_GOOD_DIR="${_urdf}/good")
add_test(NAME urdf_model_load COMMAND model_load_test)

# Every file in bad/ exits 2 with the message its first comment names.
add_test(NAME urdf_check_bad
  COMMAND bash ${_urdf}/bad_corpus.sh $<TARGET_FILE:sidcar> ${_urdf}/bad)
# Every file in good/ exits 0 with a summary and no warning.
add_test(NAME urdf_check_good
  COMMAND bash ${_urdf}/good_files.sh $<TARGET_FILE:sidcar> ${_urdf}/good)
# The shared zoo of real-world URDFs meets its README's outcomes.
add_test(NAME urdf_check_zoo
  COMMAND bash ${_urdf}/zoo.sh $<TARGET_FILE:sidcar>
          ${SIDCAR_SHARED_DIR}/urdf-zoo)
# ROS's check_urdf accepts vehicles/*.urdf and tests/urdf/good/*.urdf.
add_test(NAME urdf_check_urdf_accepts
  COMMAND bash ${_urdf}/check_urdf.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(urdf_check_zoo urdf_check_urdf_accepts PROPERTIES
  SKIP_RETURN_CODE 77)

# libFuzzer target (clang; tests/urdf/fuzz.sh configures such a build).
if(SIDCAR_FUZZ)
  add_executable(fuzz_loader fuzz_loader.c)
  target_link_libraries(fuzz_loader PRIVATE sidcar_model)
  target_compile_options(fuzz_loader PRIVATE ${SIDCAR_WARNINGS}
                         -fsanitize=fuzzer)
  target_link_options(fuzz_loader PRIVATE -fsanitize=fuzzer)
endif()
option(SIDCAR_FUZZ_TEST
  "CTest urdf_fuzz: tests/urdf/fuzz.sh (a clang build, 60 s of fuzzing)" OFF)
if(SIDCAR_FUZZ_TEST)
  add_test(NAME urdf_fuzz COMMAND bash ${_urdf}/fuzz.sh 60)
  set_tests_properties(urdf_fuzz PROPERTIES TIMEOUT 1200
    ENVIRONMENT "SIDCAR_SHARED_DIR=${SIDCAR_SHARED_DIR}")
endif()
