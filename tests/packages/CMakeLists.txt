# The package list (tools/debian-packages.txt) is complete: every file the
# build and the tests use from outside the tree maps (dpkg -S) to a listed
# package or one a listed package pulls in. Runs alone (RUN_SERIAL): it
# reads every program and dependency file of the build tree.
set(_pkg_args --list ${CMAKE_SOURCE_DIR}/tools/debian-packages.txt
  --build ${CMAKE_BINARY_DIR} --source ${CMAKE_SOURCE_DIR}
  --shared ${SIDCAR_SHARED_DIR}
  --cc ${CMAKE_C_COMPILER} --cxx ${CMAKE_CXX_COMPILER}
  --make ${CMAKE_MAKE_PROGRAM})
add_test(NAME packages_list
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/packages_test.py ${_pkg_args})
# ... and the test can fail: without libyaml-dev in the list it must fail
# naming libyaml-dev.
add_test(NAME packages_list_detects_removal
  COMMAND bash -c "! python3 \"$@\" --without libyaml-dev > \"$0\" 2>&1 && grep -q '^FAIL libyaml-dev ' \"$0\""
          ${CMAKE_CURRENT_BINARY_DIR}/without_libyaml.log
          ${CMAKE_CURRENT_SOURCE_DIR}/packages_test.py ${_pkg_args})
set_tests_properties(packages_list packages_list_detects_removal PROPERTIES
  RUN_SERIAL TRUE)
