# worker: the evaluator library (phenotype, brain, vision, physics, tasks).
# Only worker/physics includes ode/ode.h.
file(GLOB MG_WORKER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/phenotype/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/brain/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/vision/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/transport/*.cc)
mg_library(mg_worker SOURCES ${MG_WORKER_SOURCES} DEPS mg_proto Eigen3::Eigen)
target_link_libraries(mg_worker PRIVATE PkgConfig::ODE)
# service/ speaks the plain runtime messages; only transport/ includes dds/dds.h.
target_link_libraries(mg_worker PUBLIC mg_messages PRIVATE mg_wire)
