# Scheduler core, runtime loop, experiment-runner backend and synchronous
# evaluator (coordinator/scheduler), against an in-memory transport: no
# DDS, no physics.
mg_add_test(scheduler_test SOURCES scheduler_test.cc batching_test.cc rejections_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(scheduler_runner_test SOURCES runner_runtime_test.cc DEPS mg_coordinator mg_test_support LABELS unit tsan)
mg_add_test(scheduler_backend_test SOURCES runtime_backend_test.cc DEPS mg_coordinator LABELS unit)
