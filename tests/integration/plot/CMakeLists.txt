# `morphogrid plot` end to end: a miniature two-tier study run with
# `morphogrid run`, then SVG and PNG figures, bad inputs, read-only use;
# and plots drawn while `run` is writing the database.
mg_add_test(plot_cli_test SOURCES plot_cli_test.cc DEPS mg_test_support LABELS integration TIMEOUT 120)
add_dependencies(plot_cli_test morphogrid)
find_package(SQLite3 REQUIRED)
mg_add_test(plot_live_test SOURCES plot_live_test.cc DEPS mg_test_db_query mg_test_child SQLite::SQLite3
            LABELS integration TIMEOUT 180)
add_dependencies(plot_live_test morphogrid)
