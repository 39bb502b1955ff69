# coordinator/evolution: the GA of one Training Ground, its operators,
# vision infusion and RNG streams; sees evaluation only through the
# Evaluator interface (evaluator.h).
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_evolution SOURCES ${MG_PART_SOURCES} DEPS mg_proto)
