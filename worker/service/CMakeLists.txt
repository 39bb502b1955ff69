# worker/service: the worker service and its evaluator processes, over the
# WorkerTransport interface (transport.h). Speaks the plain runtime
# messages (mg_messages), never DDS.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_service SOURCES ${MG_PART_SOURCES} DEPS mg_messages mg_proto)
target_link_libraries(mg_worker_service PRIVATE mg_worker_eval)
