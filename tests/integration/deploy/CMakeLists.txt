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

# deploy/: the systemd units (systemd-analyze verify on an installed tree;
# their ExecStart= lines run to the digest of `morphogrid run` on loopback
# DDS, domain id 191; 192 inside a container), the Kubernetes manifests (schemas,
# command lines), and the container image built without a registry (slow).
mg_library(mg_test_deploy SOURCES unit_file.cc cli_options.cc install_tree.cc DEPS mg_test_support)
target_compile_definitions(mg_test_deploy PRIVATE MG_CMAKE_COMMAND="${CMAKE_COMMAND}" MG_BINARY_DIR="${PROJECT_BINARY_DIR}")

mg_add_test(deploy_systemd_test SOURCES systemd_test.cc DEPS mg_test_deploy mg_test_child mg_test_pki nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 180)
add_dependencies(deploy_systemd_test morphogrid)

# The Python tools of the tests (deploy/local/tools.sh installs them).
set(MG_TOOLS_VENV ${PROJECT_SOURCE_DIR}/build/tools-venv CACHE PATH "The venv of deploy/local/tools.sh")
mg_add_test(deploy_k8s_test SOURCES k8s_test.cc DEPS mg_test_deploy nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 180)
target_compile_definitions(deploy_k8s_test PRIVATE MG_TOOLS_VENV="${MG_TOOLS_VENV}")
add_dependencies(deploy_k8s_test morphogrid)

# Builds the container image (minutes: base images from Debian's mirror,
# then a full compile in the build stage); root, podman, mmdebstrap.
mg_add_test(deploy_container_test SOURCES container_test.cc DEPS mg_test_deploy LABELS slow TIMEOUT 5400)
add_dependencies(deploy_container_test morphogrid)

# A coordinator and a worker without a DDS configuration stay on loopback
# (cli/dds_config.h): inside a namespace of the test, with a counter of the
# UDP packets leaving on any other interface.
mg_add_test(deploy_dds_default_test SOURCES dds_default_test.cc DEPS mg_test_support LABELS integration TIMEOUT 400)
add_dependencies(deploy_dds_default_test morphogrid)
