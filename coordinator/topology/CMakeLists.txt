# coordinator/topology: parsing and checking a topology file. The only part
# that includes toml++ (toml_reader.h is internal to this folder).
find_package(tomlplusplus REQUIRED)
file(GLOB MG_PART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_coordinator_topology SOURCES ${MG_PART_SOURCES} DEPS mg_coordinator_evolution mg_proto)
target_link_libraries(mg_coordinator_topology PRIVATE tomlplusplus::tomlplusplus)
