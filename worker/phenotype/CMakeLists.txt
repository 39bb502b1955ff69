# worker/phenotype: the fixed model of a creature grown from its genome.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_phenotype SOURCES ${MG_PART_SOURCES} DEPS mg_worker_brain mg_proto Eigen3::Eigen)
