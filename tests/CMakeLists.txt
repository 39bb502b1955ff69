# Tests mirror the sources. Every folder with a CMakeLists.txt registers its
# tests with mg_add_test(... LABELS unit|integration|slow [tsan]; tsan: also run under
# ThreadSanitizer, docs/reliability.md "Sanitizers"). tests/fuzz is
# added by the top-level CMakeLists.txt (it builds the fuzz targets even
# without the test suite).
file(GLOB_RECURSE MG_TEST_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(FILTER MG_TEST_LISTS EXCLUDE REGEX "/tests/fuzz/")
foreach(list_file ${MG_TEST_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
