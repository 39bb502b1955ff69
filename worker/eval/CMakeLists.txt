# worker/eval: evaluating one creature (genome in, fitness out), the guards
# and the task fitnesses.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_eval SOURCES ${MG_PART_SOURCES}
           DEPS mg_worker_phenotype mg_worker_physics mg_proto Eigen3::Eigen)
target_link_libraries(mg_worker_eval PRIVATE mg_worker_brain mg_worker_vision)
