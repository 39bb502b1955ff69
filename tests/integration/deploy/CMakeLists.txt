# deploy/: the systemd units (systemd-analyze verify on an installed tree;
# their ExecStart= lines run to the digest of `morphogrid run` on loopback
# DDS, domain id 191 is this folder's), the Kubernetes manifests (schemas,
# command lines), and the container image built without a registry (slow).
mg_library(mg_test_deploy SOURCES unit_file.cc cli_options.cc install_tree.cc DEPS mg_test_support)
target_compile_definitions(mg_test_deploy PRIVATE MG_CMAKE_COMMAND="${CMAKE_COMMAND}" MG_BINARY_DIR="${PROJECT_BINARY_DIR}")

mg_add_test(deploy_systemd_test SOURCES systemd_test.cc DEPS mg_test_deploy mg_test_child nlohmann_json::nlohmann_json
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
