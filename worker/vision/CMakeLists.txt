# worker/vision: the light sensor, a pure function of pose and light.
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_worker_vision SOURCES ${MG_PART_SOURCES} DEPS mg_proto Eigen3::Eigen)
