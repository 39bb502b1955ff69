# coordinator/figures: the fitness figure as data (series, envelopes, axis
# ticks); no drawing library here.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_figures SOURCES ${MG_PART_SOURCES} DEPS mg_coordinator_store mg_proto)
