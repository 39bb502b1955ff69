# The dashboard (coordinator/dashboard, `morphogrid coordinator --http`):
# HTTP-level tests of every endpoint on a database from a finished run, and
# a headless-Chromium test of the page against a running coordinator and
# worker on the loopback DDS configuration (domain ids 171-174 are this
# folder's). Screenshots go to the test artifacts (tests/support/chromium.h).
pkg_check_modules(MG_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

mg_add_test(dashboard_http_test SOURCES dashboard_http_test.cc
            DEPS mg_coordinator mg_test_child PkgConfig::MG_TEST_HTTPLIB nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 120)
add_dependencies(dashboard_http_test morphogrid)

mg_add_test(dashboard_browser_test SOURCES dashboard_browser_test.cc
            DEPS mg_coordinator mg_test_child mg_test_support mg_test_chromium PkgConfig::MG_TEST_HTTPLIB nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 600)
add_dependencies(dashboard_browser_test morphogrid)
# One headless Chromium at a time (on 2 cores, two at once only slow each
# other down).
set_tests_properties(dashboard_browser_test PROPERTIES RESOURCE_LOCK chromium)
