# deploy/slurm/morphogrid.sbatch on a Slurm cluster the test makes for
# itself (munge, slurmctld and two slurmd in network namespaces of its own).
# A bash script: it drives daemons and Slurm commands, not C++ APIs. Needs
# root; skipped (exit 77) without it unless MG_REQUIRE_SLURM=1 (CI sets it).
mg_sanitizer_wrapper(wrapper slurm_deploy_test)
add_test(NAME slurm_deploy_test COMMAND ${wrapper} bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh)
set_tests_properties(slurm_deploy_test PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "MG_CLI=$<TARGET_FILE:morphogrid>;MG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
