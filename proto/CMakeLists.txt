# proto: the shared language of all processes (genome model and codecs,
# task and result types, RNG streams, digests). Depends on no other part.
file(GLOB MG_PROTO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/genome/*.cc)
mg_library(mg_proto SOURCES ${MG_PROTO_SOURCES})
target_link_libraries(mg_proto PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH)
