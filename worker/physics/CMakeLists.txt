# worker/physics: one ODE world per creature. The only part that includes
# ode/ode.h (private: World, the public face, hides ODE).
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_physics SOURCES ${MG_PART_SOURCES} DEPS mg_worker_phenotype mg_proto Eigen3::Eigen)
target_link_libraries(mg_worker_physics PRIVATE PkgConfig::ODE)
