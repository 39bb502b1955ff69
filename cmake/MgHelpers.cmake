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

# mg_sanitizer_wrapper(out_var test_name): in a sanitizer build (MG_SANITIZE,
# MG_TSAN) the command prefix that runs test `test_name` through
# tests/sanitizers/run_test.sh, which fails the test on any sanitizer report
# of its processes and their children (docs/reliability.md, "Sanitizers");
# empty otherwise.
function(mg_sanitizer_wrapper out_var test_name)
  set(prefix "")
  if(MG_SANITIZE OR MG_TSAN)
    if(MG_TSAN)
      set(kind tsan)
    else()
      set(kind asan)
    endif()
    set(prefix ${PROJECT_SOURCE_DIR}/tests/sanitizers/run_test.sh ${kind}
        ${PROJECT_BINARY_DIR}/sanitizer-reports/${test_name} ${PROJECT_SOURCE_DIR})
  endif()
  set(${out_var} ${prefix} PARENT_SCOPE)
endfunction()

# mg_add_test(name SOURCES... [DEPS ...] [LABELS ...] [TIMEOUT s]):
# one GoogleTest executable registered with CTest under the given labels
# (unit, integration, slow; tsan in addition: also run under ThreadSanitizer).
function(mg_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  # The tsan build (MG_TSAN) builds only the tests labelled tsan, those of
  # the code that runs on more than one thread (docs/reliability.md,
  # "Sanitizers"); the others stay registered (ctest -L tsan runs the built ones).
  set(exclude "")
  if(MG_TSAN AND NOT "tsan" IN_LIST ARG_LABELS)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${name} ${exclude} ${ARG_SOURCES})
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
  # Sanitized code runs several times slower (ASan's build is also -O0).
  if(MG_SANITIZE OR MG_TSAN)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${MG_SANITIZER_TIMEOUT_FACTOR}")
  endif()
  mg_sanitizer_wrapper(wrapper ${name})
  add_test(NAME ${name} COMMAND ${wrapper} $<TARGET_FILE:${name}> --gtest_color=no)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "MG_CLI=$<TARGET_FILE:morphogrid>;MG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
