# worker/brain: the compiled recurrent network of a creature and its state.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_brain SOURCES ${MG_PART_SOURCES} DEPS mg_proto)
