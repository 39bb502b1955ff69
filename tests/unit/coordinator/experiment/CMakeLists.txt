find_package(SQLite3 REQUIRED)
mg_add_test(experiment_pools_test SOURCES pools_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(experiment_runner_test SOURCES runner_test.cc DEPS mg_coordinator mg_test_support SQLite::SQLite3
            LABELS unit tsan)
mg_add_test(experiment_submissions_test SOURCES submissions_test.cc DEPS mg_coordinator mg_test_support LABELS unit tsan)
mg_add_test(experiment_step_writer_test SOURCES step_writer_test.cc DEPS mg_coordinator mg_test_support LABELS unit tsan)
