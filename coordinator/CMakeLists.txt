# coordinator: evolution (GA, operators, vision infusion), and later the
# topology parser, store, scheduler and transport. Never includes worker/.
file(GLOB MG_COORDINATOR_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/evolution/*.cc)
if(MG_COORDINATOR_SOURCES)
  mg_library(mg_coordinator SOURCES ${MG_COORDINATOR_SOURCES} DEPS mg_proto)
else()
  add_library(mg_coordinator INTERFACE)
  target_link_libraries(mg_coordinator INTERFACE mg_proto)
endif()
