# worker/transport: the worker's side of the runtime over Cyclone DDS. The
# worker's only part that includes dds/dds.h (through mg_wire, private: its
# public header does not include DDS).
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_transport SOURCES ${MG_PART_SOURCES} DEPS mg_worker_service mg_proto)
target_link_libraries(mg_worker_transport PRIVATE mg_wire)
