# Deployment paths tested on one machine: the coordinator and workers on
# "hosts" that are network namespaces joined by a bridge in a namespace of
# its own (tests/support/netns.h); needs root and iproute2, nftables for
# the packet-loss test (deploy/local/deps.sh). DDS domain 161.
mg_add_test(deploy_multihost_test SOURCES multihost_test.cc
            DEPS mg_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 300)
add_dependencies(deploy_multihost_test morphogrid)
