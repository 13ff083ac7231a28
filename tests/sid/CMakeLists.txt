# The SID law, its backbone curves and the rig (src/sid, libm only).
sidcar_test(sid_curve_test sidcar_sid)
sidcar_test(sid_law_test sidcar_sid)

# The rig through the command line, against the paper's appendix output.
sidcar_test(rig_reference_test sidcar_sid sidcar_io)
target_compile_definitions(rig_reference_test PRIVATE
  SIDCAR_EXE="$<TARGET_FILE:sidcar>"
  SIDCAR_REFERENCE_DIR="${SIDCAR_SHARED_DIR}/reference/sid-appendix")
sidcar_test(sid_reversal_test sidcar_sid)
sidcar_test(sid_tracking_test sidcar_sid)
sidcar_test(sid_ladder_test sidcar_sid)
