# sidcar sweep (src/cli/cmd_sweep.c, docs/sweep.md).

# Here: designs, resume, statuses, metrics and sensitivities against
# their definitions, bad specs and options.
# sweep.h5 is read with h5py: Debian's python3-h5py, the system's python3.
find_program(SIDCAR_SYSTEM_PYTHON3 python3 PATHS /usr/bin /bin
             NO_DEFAULT_PATH REQUIRED)
add_test(NAME sweep_local
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/local.sh
          $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/local ${SIDCAR_SYSTEM_PYTHON3})

# On a real one-node Slurm cluster the test starts and stops (munged,
# slurmctld, slurmd; root): the job array's table = --jobs 2's, --collect
# half-way, resume, a point past its time limit. About 90 s, a minute of it
# the time limit (Slurm's least: 1 minute). Not in the sanitizer round:
# what it adds to sweep_local is Slurm's side, not sidcar's code.
if(NOT SIDCAR_SANITIZE)
  add_test(NAME sweep_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh
            $<TARGET_FILE:sidcar> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(sweep_slurm PROPERTIES TIMEOUT 400
    SKIP_RETURN_CODE 77 LABELS slurm)
endif()
