# `morphogrid run` (docs/cli.md "run"): its parts without processes (the
# embedded DDS configuration, session domains, live-workers snapshot), and
# end to end with local worker processes on loopback DDS (each run picks
# its own domain in 210-229 and discovery tag, coordinator/service/local_workers.h).
mg_add_test(run_parts_test SOURCES run_parts_test.cc
            DEPS mg_cli mg_service mg_coordinator nlohmann_json::nlohmann_json LABELS unit)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MG_RUN_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
mg_add_test(run_workers_test SOURCES run_workers_test.cc
            DEPS mg_service mg_coordinator mg_wire mg_test_child mg_test_chromium PkgConfig::MG_RUN_TEST_HTTPLIB
            nlohmann_json::nlohmann_json LABELS integration TIMEOUT 600)
add_dependencies(run_workers_test morphogrid)
# Supervision: a crashed coordinator process and crashed local workers are
# started again and the run ends with the undisturbed digest; SIGINT is a
# clean stop; a coordinator that keeps crashing uses up --max-restarts.
mg_add_test(run_supervise_test SOURCES run_supervise_test.cc
            DEPS mg_coordinator mg_test_child LABELS integration TIMEOUT 240)
add_dependencies(run_supervise_test morphogrid)
