# Unit and acceptance tests, a folder per layer as in src/ (each with its
# CMakeLists.txt). Each C test is one executable; CTest runs it.
function(sidcar_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# vehicles/global_car.urdf is generated: the committed file must be what
# tools/global_car_urdf.py writes, byte for byte.
add_test(NAME global_car_urdf_generated
  COMMAND bash -c "python3 \"$1\"/tools/global_car_urdf.py \"$2\" && cmp -- \"$2\" \"$1\"/vehicles/global_car.urdf"
          bash ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/global_car_generated.urdf)

# Areas with their own test folders (each has a CMakeLists.txt).
foreach(area sid fit io engine ode urdf sim scenario render cli modes sweep install packages)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
