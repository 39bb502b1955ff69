# Scheduler core, runtime loop and ground driver (coordinator/scheduler),
# against an in-memory transport: no DDS, no physics.
mg_add_test(scheduler_test SOURCES scheduler_test.cc batching_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(scheduler_driver_test SOURCES driver_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(scheduler_backend_test SOURCES runtime_backend_test.cc DEPS mg_coordinator LABELS unit)
