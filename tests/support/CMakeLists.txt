# Test support shared by the browser tests: headless Chromium (chromium.h).
mg_library(mg_test_chromium SOURCES chromium.cc)
target_compile_definitions(mg_test_chromium PRIVATE MG_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The harness itself, against a small page written by the test.
mg_add_test(support_chromium_test SOURCES chromium_test.cc DEPS mg_test_chromium LABELS integration
            TIMEOUT 120)
set_tests_properties(support_chromium_test PROPERTIES RESOURCE_LOCK chromium)
