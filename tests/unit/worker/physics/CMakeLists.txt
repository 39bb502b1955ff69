mg_add_test(physics_world_test SOURCES world_test.cc DEPS mg_worker_physics LABELS unit)
