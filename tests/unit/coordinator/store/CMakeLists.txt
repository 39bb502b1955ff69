# Store tests; they include sqlite3.h themselves to damage databases on purpose.
find_package(SQLite3 REQUIRED)
mg_add_test(store_test SOURCES store_test.cc DEPS mg_coordinator mg_test_support SQLite::SQLite3 LABELS unit)
mg_add_test(ga_snapshot_test SOURCES snapshot_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(sqlite_db_test SOURCES sqlite_db_test.cc DEPS mg_coordinator mg_test_support SQLite::SQLite3 LABELS unit)
