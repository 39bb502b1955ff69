# export and replay (replay/*.h, plot/timelapse.h, plot/replay_file.h,
# web/replay_viewer.js): the library functions, the commands as child
# processes, and the viewer in headless Chromium. Each binary runs a small
# two-tier experiment in-process first (replay_db.h).
find_package(SQLite3 REQUIRED)

add_library(mg_test_replay STATIC replay_db.cc)
target_include_directories(mg_test_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mg_test_replay PUBLIC mg_cli mg_plot mg_replay mg_coordinator mg_worker mg_proto mg_web
                      nlohmann_json::nlohmann_json mg_test_support GTest::gtest)
mg_target_warnings(mg_test_replay)

mg_add_test(replay_test SOURCES replay_test.cc DEPS mg_test_replay mg_test_chromium LABELS integration
            TIMEOUT 180)
mg_add_test(replay_browser_test SOURCES replay_browser_test.cc DEPS mg_test_replay mg_test_chromium
            LABELS integration TIMEOUT 240)
mg_add_test(replay_cli_test SOURCES replay_cli_test.cc DEPS mg_test_replay SQLite::SQLite3 LABELS integration
            TIMEOUT 240)
add_dependencies(replay_cli_test morphogrid)
# One headless Chromium at a time (see tests/integration/dashboard).
set_tests_properties(replay_browser_test PROPERTIES RESOURCE_LOCK chromium)
# Light trials: a second small experiment with trials = 3 (a few seconds).
mg_add_test(replay_trials_test SOURCES replay_trials_test.cc DEPS mg_test_replay LABELS integration TIMEOUT 120)
add_dependencies(replay_trials_test morphogrid)
# assess: held-out placements of the trials experiment's final best.
mg_add_test(assess_cli_test SOURCES assess_cli_test.cc DEPS mg_test_replay mg_test_db_query mg_analysis LABELS integration TIMEOUT 180)
add_dependencies(assess_cli_test morphogrid)
