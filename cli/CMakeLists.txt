# cli: the one user-facing binary, thin over the libraries.
file(GLOB MG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(morphogrid ${MG_CLI_SOURCES})
target_include_directories(morphogrid PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(morphogrid PRIVATE mg_coordinator mg_worker mg_proto mg_web
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
mg_target_warnings(morphogrid)
# plot_*.cc draw the fitness figure with cairo (Debian libcairo2-dev): SVG and PNG.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(morphogrid PRIVATE PkgConfig::CAIRO)
