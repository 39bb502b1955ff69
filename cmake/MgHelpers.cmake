# Shared CMake helpers: per-target warnings and the test registration helper.

# mg_target_warnings(target): the project's warning set, errors under MG_WERROR.
function(mg_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  # GCC 12 at -O3 reports -Wrestrict on ordinary std::string concatenation
  # (GCC bug 105329, a false positive inside libstdc++'s char_traits).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(MG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(MG_ENABLE_ASSERTS)
    target_compile_definitions(${target} PUBLIC MG_ENABLE_ASSERTS=1)
  endif()
endfunction()

# mg_library(name SOURCES... [DEPS ...]): a project library with warnings applied.
function(mg_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mg_library(${name}): no sources")
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  mg_target_warnings(${name})
endfunction()

# mg_add_test(name SOURCES... [DEPS ...] [LABELS ...] [TIMEOUT s]):
# one GoogleTest executable registered with CTest under the given labels
# (unit, integration, slow).
function(mg_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # The tests run on the executables' allocator (mg_malloc).
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock mg_malloc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  mg_target_warnings(${name})
  target_compile_definitions(${name} PRIVATE
    MG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "MG_CLI=$<TARGET_FILE:morphogrid>;MG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
