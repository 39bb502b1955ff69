find_package(SQLite3 REQUIRED)
mg_add_test(experiment_pools_test SOURCES pools_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(experiment_runner_test SOURCES runner_test.cc DEPS mg_coordinator SQLite::SQLite3 LABELS unit)
mg_add_test(experiment_submissions_test SOURCES submissions_test.cc DEPS mg_coordinator LABELS unit)
