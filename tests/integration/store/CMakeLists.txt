# `morphogrid run` as a child process: SIGKILL at many moments and restart,
# SIGINT, bad topologies, several experiments in one run, the digest command.
find_package(SQLite3 REQUIRED)
mg_library(mg_test_db_query SOURCES db_query.cc DEPS GTest::gtest SQLite::SQLite3)
mg_add_test(store_run_cli_test SOURCES run_cli_test.cc DEPS mg_test_db_query mg_test_child
            LABELS integration TIMEOUT 240)
add_dependencies(store_run_cli_test morphogrid)
mg_add_test(store_submit_cli_test SOURCES submit_cli_test.cc DEPS mg_test_db_query mg_test_child
            LABELS integration TIMEOUT 240)
add_dependencies(store_submit_cli_test morphogrid)

# The database's file system full or turned read-only under `run` and
# `coordinator` (small file systems the tests mount: needs root), and
# damaged database files refused by every command that opens one
# (docs/reliability.md, "Disk and database faults").
mg_library(mg_test_scratch_fs SOURCES scratch_fs.cc DEPS mg_test_support GTest::gtest)
mg_add_test(store_disk_fault_test SOURCES disk_fault_test.cc DEPS mg_test_db_query mg_test_child mg_test_scratch_fs
            LABELS integration TIMEOUT 240)
add_dependencies(store_disk_fault_test morphogrid)
mg_add_test(store_corrupt_db_test SOURCES corrupt_db_test.cc DEPS mg_test_db_query mg_test_child
            LABELS integration TIMEOUT 240)
add_dependencies(store_corrupt_db_test morphogrid)
