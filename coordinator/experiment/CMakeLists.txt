# coordinator/experiment: the experiment runner over an EvalBackend, the
# tier rules, the step writer and submissions.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_experiment SOURCES ${MG_PART_SOURCES}
           DEPS mg_coordinator_evolution mg_coordinator_topology mg_coordinator_store mg_proto)
