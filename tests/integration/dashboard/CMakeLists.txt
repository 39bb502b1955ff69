# The dashboard (coordinator/dashboard, `morphogrid coordinator --http`):
# HTTP-level tests of every endpoint on a database from a finished run, and
# a headless-Chromium test of the page against a running coordinator and
# worker on the loopback DDS configuration (domain ids 171-174 are this
# folder's). The grouped view at the vision study's scale (620 ground
# instances, study_db.h: made in this process with a fake evaluator, no
# DDS) over HTTP and in Chromium. Screenshots go to the test artifacts
# (tests/support/chromium.h).
pkg_check_modules(MG_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

mg_add_test(dashboard_http_test SOURCES dashboard_http_test.cc
            DEPS mg_coordinator mg_test_child PkgConfig::MG_TEST_HTTPLIB nlohmann_json::nlohmann_json
            LABELS integration tsan TIMEOUT 120)
add_dependencies(dashboard_http_test morphogrid)

mg_add_test(dashboard_browser_test SOURCES dashboard_browser_test.cc
            DEPS mg_coordinator mg_test_child mg_test_support mg_test_chromium PkgConfig::MG_TEST_HTTPLIB nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 600)
add_dependencies(dashboard_browser_test morphogrid)

mg_library(mg_test_study_db SOURCES study_db.cc DEPS mg_coordinator mg_test_db_query mg_test_support GTest::gtest)

mg_add_test(dashboard_study_test SOURCES dashboard_study_test.cc
            DEPS mg_test_study_db mg_coordinator mg_test_db_query mg_test_support PkgConfig::MG_TEST_HTTPLIB
                 nlohmann_json::nlohmann_json
            LABELS integration tsan TIMEOUT 120)

mg_add_test(dashboard_study_browser_test SOURCES dashboard_study_browser_test.cc
            DEPS mg_test_study_db mg_coordinator mg_replay mg_test_support mg_test_chromium PkgConfig::MG_TEST_HTTPLIB
                 nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 300)

# The slow forms: the same tests on curves of about the study's length
# (101 points a ground: tournaments = 100), for the payload sizes and
# render times docs/dashboard.md reports.
foreach(test IN ITEMS dashboard_study_test dashboard_study_browser_test)
  add_test(NAME ${test}_long_curves COMMAND ${test} --gtest_color=no)
  set_tests_properties(${test}_long_curves PROPERTIES LABELS slow TIMEOUT 600
    ENVIRONMENT "MG_STUDY_TOURNAMENTS=100;MG_CLI=$<TARGET_FILE:morphogrid>;MG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

# One headless Chromium at a time (on 2 cores, two at once only slow each
# other down).
set_tests_properties(dashboard_browser_test dashboard_study_browser_test dashboard_study_browser_test_long_curves
                     PROPERTIES RESOURCE_LOCK chromium)
