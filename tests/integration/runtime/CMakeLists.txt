# The distributed runtime: worker service with forked evaluator processes,
# and multi-process runs of `morphogrid coordinator` and `worker` over the
# loopback DDS configuration (deploy/dds/loopback.xml), one domain id per
# test (148 and 151-159 are this folder's).
mg_add_test(runtime_worker_service_test SOURCES worker_service_test.cc DEPS mg_worker LABELS integration tsan
            TIMEOUT 120)
# `morphogrid` children on the loopback DDS configuration (child_process.h),
# for the integration tests of every folder.
mg_library(mg_test_child SOURCES child_process.cc DEPS mg_test_support)
mg_add_test(runtime_processes_test SOURCES runtime_test.cc
            DEPS mg_coordinator mg_worker mg_test_child nlohmann_json::nlohmann_json LABELS integration tsan TIMEOUT 900)
add_dependencies(runtime_processes_test morphogrid)
# Refused messages by kind, against a coordinator with its dashboard (domain 148).
pkg_check_modules(MG_RUNTIME_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
mg_add_test(runtime_hostile_messages_test SOURCES hostile_messages_test.cc
            DEPS mg_coordinator mg_worker mg_wire mg_test_child PkgConfig::MG_RUNTIME_HTTPLIB nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 300)
add_dependencies(runtime_hostile_messages_test morphogrid)
