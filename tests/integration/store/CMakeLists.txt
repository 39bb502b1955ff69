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
