mg_add_test(topology_test SOURCES topology_test.cc DEPS mg_coordinator mg_test_support LABELS unit)
