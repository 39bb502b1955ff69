# The status model (coordinator/status) over a store filled by the runner
# with a fake evaluator.
find_package(SQLite3 REQUIRED)
mg_add_test(status_model_test SOURCES status_test.cc DEPS mg_coordinator SQLite::SQLite3 LABELS unit)
