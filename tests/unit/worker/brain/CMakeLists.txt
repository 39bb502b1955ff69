mg_add_test(brain_test SOURCES brain_test.cc DEPS mg_worker_brain LABELS unit)
