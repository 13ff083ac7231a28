# The engine layer: cylinder pressure, friction, starter, governor (libm only).
add_library(sidcar_engine STATIC engine.c slider_crank.c)
target_include_directories(sidcar_engine PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(sidcar_engine PUBLIC m)
target_compile_options(sidcar_engine PRIVATE ${SIDCAR_WARNINGS})
