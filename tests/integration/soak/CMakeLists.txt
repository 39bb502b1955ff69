# Soak: one two-tier run of `morphogrid coordinator` and `morphogrid worker`
# processes on the loopback DDS configuration while workers are SIGKILLed,
# added and removed and the coordinator is SIGKILLed and restarted; it must
# end with the digest of an undisturbed run (soak.h). Domain ids 165-166 are
# this folder's. The short form runs in the default suite, the long one
# (20 worker kills, 3 coordinator kills) under `slow`.
find_package(SQLite3 REQUIRED)
mg_library(mg_test_soak SOURCES soak.cc DEPS mg_test_child mg_proto SQLite::SQLite3 nlohmann_json::nlohmann_json GTest::gtest)
mg_add_test(soak_short_test SOURCES soak_short_test.cc DEPS mg_test_soak LABELS integration TIMEOUT 600)
add_dependencies(soak_short_test morphogrid)
mg_add_test(soak_test SOURCES soak_long_test.cc DEPS mg_test_soak LABELS slow TIMEOUT 1800)
add_dependencies(soak_test morphogrid)
