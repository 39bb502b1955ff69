# Deployment paths tested on one machine: the coordinator and workers on
# "hosts" that are network namespaces joined by a bridge in a namespace of
# its own (tests/support/netns.h, multihost_run.h). Needs root, iproute2,
# and nftables for packet loss (deploy/local/deps.sh); without namespaces
# the tests are skipped, unless MG_REQUIRE_NETNS=1 (CI). DDS domain 161,
# inside the test's own namespaces only.
# lines_with() of child_process.h reads the processes' logs.
mg_library(mg_test_multihost SOURCES multihost_run.cc
           DEPS mg_test_child mg_test_support nlohmann_json::nlohmann_json GTest::gtest)
mg_add_test(deploy_multihost_test SOURCES multihost_test.cc DEPS mg_test_multihost LABELS integration TIMEOUT 400)
add_dependencies(deploy_multihost_test morphogrid)
# The longer form: three cuts and a coordinator restart under packet loss.
mg_add_test(deploy_multihost_slow_test SOURCES multihost_slow_test.cc DEPS mg_test_multihost LABELS slow TIMEOUT 600)
add_dependencies(deploy_multihost_slow_test morphogrid)
