# proto: the shared language of all processes (genome model and codecs,
# task and result types, RNG streams, digests). Depends on no other part.
file(GLOB MG_PROTO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/genome/*.cc)
mg_library(mg_proto SOURCES ${MG_PROTO_SOURCES})
target_link_libraries(mg_proto PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH)
# proto/version.h: the project version, generated from project(VERSION) so
# that the number is written in one place only.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/proto/version.h @ONLY)
target_include_directories(mg_proto PUBLIC ${PROJECT_BINARY_DIR}/generated)
