# `morphogrid status` and `watch` end to end: a two-tier run to completion
# read back from the database (checked with plain SQL), reads while a run
# writes, errors, and the live cluster over the loopback DDS configuration
# (domain ids 181-184 are this folder's).
find_package(SQLite3 REQUIRED)
mg_add_test(status_cli_test SOURCES status_cli_test.cc
            DEPS mg_test_child nlohmann_json::nlohmann_json SQLite::SQLite3 LABELS integration TIMEOUT 300)
add_dependencies(status_cli_test morphogrid)
