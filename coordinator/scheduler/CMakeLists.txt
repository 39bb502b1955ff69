# coordinator/scheduler: batching, the scheduler and the coordinator's event
# loop over the CoordinatorTransport interface (transport.h). Speaks the
# plain runtime messages (mg_messages), never DDS.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_scheduler SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_evolution mg_coordinator_experiment mg_messages mg_proto)
