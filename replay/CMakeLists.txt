# replay: re-simulation of a stored individual (docs/replay.md): the
# trajectory of its bodies, as JSON and as the standalone 3-D replay page.
# Reads the coordinator's store and evaluates with the worker library; the
# time-lapse figure of a trajectory is drawn by plot/.
file(GLOB MG_REPLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_replay SOURCES ${MG_REPLAY_SOURCES} DEPS mg_coordinator mg_worker mg_proto)
target_link_libraries(mg_replay PRIVATE mg_web nlohmann_json::nlohmann_json)
