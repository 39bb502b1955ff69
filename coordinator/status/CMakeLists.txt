# coordinator/status: the status model (status.h, JSON through
# nlohmann_json), its text forms, and StatusSource over a store or a
# StatusFeed; the DDS feed is coordinator/transport's.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_status SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_store mg_proto nlohmann_json::nlohmann_json)
