# coordinator/dashboard: the HTTP server of `--http` and the JSON it serves.
# The only part that includes cpp-httplib (Debian libcpp-httplib-dev, a
# compiled library; its pkg-config file also defines the TLS/zlib/brotli
# switches that its header must be read with). The web assets are built in
# (mg_web).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_dashboard SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_store mg_proto nlohmann_json::nlohmann_json)
target_link_libraries(mg_coordinator_dashboard PRIVATE mg_coordinator_status mg_web PkgConfig::CPP_HTTPLIB)
