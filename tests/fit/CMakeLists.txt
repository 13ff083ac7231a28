# sidcar fit: SID parameters from measured data (src/fit, cminpack).
sidcar_test(fit_test sidcar_fit sidcar_io)
target_compile_definitions(fit_test PRIVATE
  SIDCAR_REFERENCE_DIR="${SIDCAR_SHARED_DIR}/reference/sid-appendix")
# The command line: the appendix's loops, warnings, bad input, exit codes.
add_test(NAME fit_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_cli.sh $<TARGET_FILE:sidcar>
          ${SIDCAR_SHARED_DIR}/reference/sid-appendix
          ${CMAKE_CURRENT_BINARY_DIR}/fit_cli)
