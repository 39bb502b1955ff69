mg_add_test(unroll_test SOURCES unroll_test.cc DEPS mg_proto LABELS unit)
