# proto/idl: the DDS messages of the distributed runtime (docs/runtime.md).
#
#   mg_idl_types  the idlc-generated C types (one .idl per concern)
#   mg_messages   plain C++ forms of the messages, no DDS (proto/idl/messages.h)
#   mg_wire       conversion between the two (proto/idl/wire.h); only the
#                 transport parts of the worker and coordinator use it.
set(MG_IDL_FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/worker.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/batch.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ground.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/submission.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/coordinator.idl)

# Every struct must say its extensibility (docs/architecture.md, "DDS rules"):
# checked here because idlc is run with the implicit-extensibility warning
# off.
foreach(idl ${MG_IDL_FILES})
  file(READ ${idl} text)
  string(REGEX REPLACE "//[^\n]*" "" text "${text}")
  string(REGEX MATCHALL "[@a-z]*[ \t\n]+struct[ \t\n]+[A-Za-z_]+" decls "${text}")
  foreach(decl ${decls})
    if(NOT decl MATCHES "^@(final|appendable|mutable)")
      message(FATAL_ERROR "${idl}: '${decl}' has no @final/@appendable annotation")
    endif()
  endforeach()
endforeach()

# BASE_DIR keeps the source layout, so the headers are included as
# "proto/idl/batch.h" and cannot clash with other headers.
idlc_generate(TARGET mg_idl_generated FILES ${MG_IDL_FILES} BASE_DIR ${PROJECT_SOURCE_DIR}
              WARNINGS no-implicit-extensibility)
add_library(mg_idl_types STATIC)
target_link_libraries(mg_idl_types PRIVATE mg_idl_generated)
target_link_libraries(mg_idl_types PUBLIC CycloneDDS::ddsc)
target_include_directories(mg_idl_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

mg_library(mg_messages SOURCES messages.cc DEPS mg_proto)
mg_library(mg_wire SOURCES wire.cc dds_handle.cc dds_security.cc DEPS mg_messages mg_idl_types)

# Cyclone's DDS Security plugins (Debian's libddsc0debian keeps them out of
# the library path); dds_security.cc loads them by absolute path.
find_file(MG_DDS_SECURITY_AUTH_PLUGIN libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
                /usr/local/lib NO_DEFAULT_PATH)
if(NOT MG_DDS_SECURITY_AUTH_PLUGIN)
  message(FATAL_ERROR "libdds_security_auth.so not found: install Debian's libddsc0debian (deploy/local/deps.sh)")
endif()
get_filename_component(MG_DDS_SECURITY_PLUGIN_DIR ${MG_DDS_SECURITY_AUTH_PLUGIN} DIRECTORY)
target_compile_definitions(mg_wire PRIVATE MG_DDS_SECURITY_PLUGIN_DIR="${MG_DDS_SECURITY_PLUGIN_DIR}")
