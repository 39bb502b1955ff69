# coordinator/service: the coordinator process that `morphogrid run` and
# `morphogrid coordinator` share (stop signals, attach or resume,
# submissions, publishing, the dashboard wiring, local worker
# supervision). Never includes worker/: re-simulation for the dashboard's
# replay panel is handed in by the caller.
file(GLOB MG_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_service SOURCES ${MG_SERVICE_SOURCES} DEPS mg_coordinator mg_proto nlohmann_json::nlohmann_json)
