# The status model (coordinator/status) over a store filled by the runner
# with a fake evaluator, its text forms, and the cluster reader
# (coordinator/transport/dds_status_reader.h) on the loopback DDS
# configuration (domain ids 185-186 are this folder's).
find_package(SQLite3 REQUIRED)
mg_add_test(status_model_test SOURCES status_test.cc DEPS mg_coordinator mg_test_support SQLite::SQLite3 LABELS unit)
mg_add_test(status_text_test SOURCES status_text_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(status_reader_test SOURCES status_reader_test.cc DEPS mg_coordinator mg_wire LABELS unit tsan TIMEOUT 120)
