# coordinator/transport: the coordinator's side of the runtime, submissions
# and the status reader over Cyclone DDS. The coordinator's only part that
# includes dds/dds.h (through mg_wire, private: no public header here
# includes DDS).
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_transport SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_scheduler mg_coordinator_status mg_coordinator_experiment mg_messages mg_proto)
target_link_libraries(mg_coordinator_transport PRIVATE mg_wire)
