# `morphogrid run` (docs/cli.md "run"): its parts without processes (the
# embedded DDS configuration, session domains, live-workers snapshot), and
# end to end with local worker processes on loopback DDS (each run picks
# its own domain in 210-229 and discovery tag, coordinator/service/local_workers.h).
mg_add_test(run_parts_test SOURCES run_parts_test.cc
            DEPS mg_cli mg_service mg_coordinator nlohmann_json::nlohmann_json LABELS unit tsan)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MG_RUN_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
mg_add_test(run_workers_test SOURCES run_workers_test.cc
            DEPS mg_service mg_coordinator mg_wire mg_test_child mg_test_supervised_run mg_test_chromium PkgConfig::MG_RUN_TEST_HTTPLIB
            nlohmann_json::nlohmann_json LABELS integration tsan TIMEOUT 600)
add_dependencies(run_workers_test morphogrid)
# Supervision: a crashed coordinator process and crashed local workers are
# started again and the run ends with the undisturbed digest; SIGINT is a
# clean stop; a coordinator that keeps crashing uses up --max-restarts.
mg_library(mg_test_supervised_run SOURCES supervised_run.cc DEPS mg_coordinator mg_test_child GTest::gtest)
mg_add_test(run_supervise_test SOURCES run_supervise_test.cc DEPS mg_test_supervised_run
            LABELS integration TIMEOUT 240)
add_dependencies(run_supervise_test morphogrid)
# It stands in for a crash by sending the coordinator SIGSEGV with kill();
# under ASan the sanitizer's handler would take that signal and end the
# process with status 1, not by the signal the supervisor has to see.
if(MG_SANITIZE)
  set_property(TEST run_supervise_test APPEND PROPERTY ENVIRONMENT "MG_SANITIZER_OPTIONS=handle_segv=0")
endif()
# A foreign DDS client (PyPI's cyclonedds 11.0.1 from deploy/local/tools.sh,
# in MG_FOREIGN_VENV) reads mg_ground_status of a `run` and crashes its
# Cyclone 0.10.2 processes; the run still ends with the undisturbed digest.
# Skipped without the venv, unless MG_REQUIRE_FOREIGN_CLIENT=1 (CI).
set(MG_FOREIGN_VENV ${PROJECT_SOURCE_DIR}/build/foreign-venv CACHE PATH "The foreign-client venv of deploy/local/tools.sh")
mg_add_test(run_foreign_client_test SOURCES foreign_client_test.cc DEPS mg_test_supervised_run mg_test_pki
            LABELS integration TIMEOUT 240)
target_compile_definitions(run_foreign_client_test PRIVATE MG_FOREIGN_VENV="${MG_FOREIGN_VENV}")
add_dependencies(run_foreign_client_test morphogrid)
# The restart machinery without DDS: supervise(), the shared restart
# counts, LocalWorkers' backoff and budget (a self-killing stand-in worker).
mg_add_test(run_restarts_test SOURCES run_restarts_test.cc DEPS mg_service mg_test_support LABELS unit)
