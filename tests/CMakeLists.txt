# Unit and acceptance tests. Each C test is one executable; CTest runs it.
function(sidcar_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# The SID law and its backbone curves (libm only).
sidcar_test(sid_curve_test sidcar_sid)
sidcar_test(sid_law_test sidcar_sid)
# The numeric table reader (file:line errors).
sidcar_test(table_file_test sidcar_io)

# The rig through the command line, against the paper's appendix output.
sidcar_test(rig_reference_test sidcar_sid sidcar_io)
target_compile_definitions(rig_reference_test PRIVATE
  SIDCAR_EXE="$<TARGET_FILE:sidcar>"
  SIDCAR_REFERENCE_DIR="${SIDCAR_SHARED_DIR}/reference/sid-appendix")

# Bad input to sidcar rig: exit 2, a message naming file:line or option,
# and no output file left behind.
add_test(NAME rig_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/rig_bad_input.sh
          $<TARGET_FILE:sidcar> ${CMAKE_CURRENT_BINARY_DIR}/rig_bad_input)
# --help of every command documents every option with a default.
add_test(NAME cli_help
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/help.sh $<TARGET_FILE:sidcar>)

# vehicles/global_car.urdf is generated: the committed file must be what
# tools/global_car_urdf.py writes, byte for byte.
add_test(NAME global_car_urdf_generated
  COMMAND bash -c "python3 \"$1\"/tools/global_car_urdf.py \"$2\" && cmp -- \"$2\" \"$1\"/vehicles/global_car.urdf"
          bash ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/global_car_generated.urdf)

# Areas with their own test folders (each has a CMakeLists.txt).
foreach(area engine ode urdf sim render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
