# coordinator/store: the SQLite store (docs/schema.md). The only part that
# links SQLite (sqlite_db.h, its RAII owners, is internal to this folder).
find_package(SQLite3 REQUIRED)
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_store SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_evolution mg_coordinator_topology mg_proto)
target_link_libraries(mg_coordinator_store PRIVATE SQLite::SQLite3)
