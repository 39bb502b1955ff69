# Test support shared by the browser tests: headless Chromium through
# WebDriver (chromium.h; chromedriver over HTTP with cpp-httplib).
pkg_check_modules(MG_TEST_CHROMIUM_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
mg_library(mg_test_chromium SOURCES chromium.cc webdriver.cc DEPS mg_test_support nlohmann_json::nlohmann_json GTest::gtest)
target_link_libraries(mg_test_chromium PRIVATE PkgConfig::MG_TEST_CHROMIUM_HTTPLIB)
target_compile_definitions(mg_test_chromium PRIVATE MG_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The harness itself, against small pages written by the test.
mg_add_test(support_chromium_test SOURCES chromium_test.cc DEPS mg_test_chromium LABELS integration
            TIMEOUT 300)
set_tests_properties(support_chromium_test PROPERTIES RESOURCE_LOCK chromium)

# The test support library of every test that runs processes or reads
# test data: process launcher (process.h), temporary directories
# (test_dir.h), the morphogrid CLI as a child (run_cli.h), tests/data/
# files (test_data.h), waits and hand-offs (wait.h), XML well-formedness
# (xml_check.h), networks of namespaces (netns.h).
mg_library(mg_test_support
  SOURCES netns.cc process.cc run_cli.cc test_data.cc test_dir.cc wait.cc xml_check.cc
  DEPS GTest::gtest util)
target_compile_definitions(mg_test_support PRIVATE MG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mg_add_test(support_test
  SOURCES process_test.cc run_cli_test.cc test_data_test.cc test_dir_test.cc wait_test.cc xml_check_test.cc
  DEPS mg_test_support LABELS unit TIMEOUT 120)

# Networks of namespaces: needs root and iproute2 (skipped without them,
# unless MG_REQUIRE_NETNS=1).
mg_add_test(support_netns_test SOURCES netns_test.cc DEPS mg_test_support LABELS integration TIMEOUT 120)
