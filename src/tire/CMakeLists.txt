# The tire law: the simplified Magic Formula with relaxation states
# (include/sidcar/tire_law.h, docs/tire.md; libm only).
add_library(sidcar_tire STATIC tire_law.c)
target_include_directories(sidcar_tire PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(sidcar_tire PUBLIC m)
target_compile_options(sidcar_tire PRIVATE ${SIDCAR_WARNINGS})
