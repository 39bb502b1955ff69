mg_add_test(vision_test SOURCES vision_test.cc DEPS mg_worker_vision LABELS unit)
