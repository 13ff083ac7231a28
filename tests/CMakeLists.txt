# Unit and acceptance tests, a folder per layer as in src/ (each with its
# CMakeLists.txt). Each C test is one executable; CTest runs it.
function(sidcar_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

foreach(area sid io engine ode urdf sim render cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
