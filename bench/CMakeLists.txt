# Benchmarks: built with the project, run by hand (tools/bench.sh), never
# timed in tests. Each prints ratios against a baseline from the same run.
add_executable(sid_channel_bench sid_channel_bench.c)
target_link_libraries(sid_channel_bench PRIVATE sidcar_sid)
target_compile_options(sid_channel_bench PRIVATE ${SIDCAR_WARNINGS})
