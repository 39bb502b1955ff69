# cli: the one user-facing binary, thin over the libraries: it parses,
# calls a library and prints. Everything but main.cc is the library mg_cli,
# which the binary and the tests link (a test links only the parts it uses).
file(GLOB MG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM MG_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
mg_library(mg_cli SOURCES ${MG_CLI_SOURCES}
           DEPS mg_service mg_plot mg_replay mg_analysis mg_coordinator mg_worker mg_proto mg_web CLI11::CLI11
                nlohmann_json::nlohmann_json)

add_executable(morphogrid main.cc)
target_link_libraries(morphogrid PRIVATE mg_cli mg_malloc)
mg_target_warnings(morphogrid)
