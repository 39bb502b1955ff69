# Test support shared by the browser tests: headless Chromium through
# WebDriver (chromium.h; chromedriver over HTTP with cpp-httplib).
pkg_check_modules(MG_TEST_CHROMIUM_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
mg_library(mg_test_chromium SOURCES chromium.cc webdriver.cc DEPS nlohmann_json::nlohmann_json GTest::gtest)
target_link_libraries(mg_test_chromium PRIVATE PkgConfig::MG_TEST_CHROMIUM_HTTPLIB)
target_compile_definitions(mg_test_chromium PRIVATE MG_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The harness itself, against small pages written by the test.
mg_add_test(support_chromium_test SOURCES chromium_test.cc DEPS mg_test_chromium LABELS integration
            TIMEOUT 300)
set_tests_properties(support_chromium_test PROPERTIES RESOURCE_LOCK chromium)
