# coordinator: evolution (GA, operators, vision infusion), topology parsing,
# the SQLite store and the experiment runner; later the scheduler and
# transport. Never includes worker/. Only store/ includes sqlite3.h and only
# topology/ includes toml++.
find_package(SQLite3 REQUIRED)
find_package(tomlplusplus REQUIRED)

file(GLOB MG_COORDINATOR_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/evolution/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/topology/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/experiment/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/scheduler/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/transport/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/status/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/figures/*.cc)
mg_library(mg_coordinator SOURCES ${MG_COORDINATOR_SOURCES} DEPS mg_proto)
target_link_libraries(mg_coordinator PRIVATE SQLite::SQLite3 tomlplusplus::tomlplusplus)
# scheduler/ speaks the plain runtime messages; only transport/ includes dds/dds.h.
target_link_libraries(mg_coordinator PUBLIC mg_messages PRIVATE mg_wire)
# status/ gives the status report as JSON (status.h).
target_link_libraries(mg_coordinator PUBLIC nlohmann_json::nlohmann_json)
# dashboard/: the HTTP server of `--http` (Debian libcpp-httplib-dev, a
# compiled library; its pkg-config file also defines the TLS/zlib/brotli
# switches that its header must be read with) and the built-in web assets.
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(mg_coordinator PRIVATE PkgConfig::CPP_HTTPLIB mg_web)
# figures/: the fitness figure as data (series, envelopes, axis ticks); no
# drawing library here (cairo is linked only by cli/, which draws it).

# service/: the coordinator process of `run` and `coordinator` (its own target, mg_service).
add_subdirectory(service)
