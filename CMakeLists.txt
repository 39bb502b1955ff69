cmake_minimum_required(VERSION 3.25)
project(morphogrid VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MG_WERROR "Treat warnings as errors (CI)" OFF)
option(MG_ENABLE_ASSERTS "Enable MG_ASSERT programmer-error checks" ON)
option(MG_BUILD_TESTS "Build the test suite" ON)
option(MG_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# ThreadSanitizer (the preset: tsan); not together with MG_SANITIZE, the
# two runtimes cannot share a process. docs/reliability.md, "Sanitizers".
option(MG_TSAN "Build with ThreadSanitizer" OFF)
set(MG_SANITIZER_TIMEOUT_FACTOR 4 CACHE STRING "Test timeouts are multiplied by this in MG_SANITIZE and MG_TSAN builds")
# The libFuzzer targets of tests/fuzz (docs/reliability.md, "Fuzzing"); clang
# only. Every library is then compiled with the fuzzer's coverage
# instrumentation and ASan/UBSan, so the code under test is instrumented.
option(MG_FUZZ "Build the libFuzzer targets fuzz_* (clang only; the preset: fuzz)" OFF)
# The allocator of the executables (docs/performance.md, "Allocator, row binds and ground starts"):
# jemalloc (Debian libjemalloc-dev), or the C library's. Sanitizer builds
# always use the C library's, whose malloc the sanitizers replace.
set(MG_MALLOC "jemalloc" CACHE STRING "Allocator linked into the executables: jemalloc or system")
set_property(CACHE MG_MALLOC PROPERTY STRINGS jemalloc system)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MgHelpers)

# Determinism contract (docs/architecture.md): no -ffast-math, no -march=native.
# Guard against them arriving through the environment.
foreach(flag_var CMAKE_CXX_FLAGS CMAKE_C_FLAGS)
  if("${${flag_var}}" MATCHES "fast-math|march=native|Ofast")
    message(FATAL_ERROR "${flag_var} contains a flag that breaks bit-identical evaluation: ${${flag_var}}")
  endif()
endforeach()

if(MG_SANITIZE AND MG_TSAN)
  message(FATAL_ERROR "MG_SANITIZE (ASan + UBSan) and MG_TSAN cannot be on together")
endif()
if(MG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

set(MG_FUZZ_ACTIVE OFF)
if(MG_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_C_COMPILER_ID MATCHES "Clang")
    set(MG_FUZZ_ACTIVE ON)
    # fuzzer-no-link: coverage for libFuzzer without its main(), which only
    # the fuzz_* executables link (-fsanitize=fuzzer, tests/fuzz).
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  else()
    message(WARNING "MG_FUZZ needs clang (got ${CMAKE_CXX_COMPILER_ID}); the fuzz targets are not built")
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(CycloneDDS REQUIRED)

add_library(mg_malloc INTERFACE)
if(MG_SANITIZE OR MG_TSAN OR MG_FUZZ_ACTIVE OR "${CMAKE_CXX_FLAGS}" MATCHES "-fsanitize")
  set(MG_MALLOC_USED system)
else()
  set(MG_MALLOC_USED ${MG_MALLOC})
endif()
if(MG_MALLOC_USED STREQUAL "jemalloc")
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
  # --no-as-needed: nothing names a jemalloc symbol, it replaces malloc.
  target_link_libraries(mg_malloc INTERFACE "-Wl,--push-state,--no-as-needed" PkgConfig::JEMALLOC "-Wl,--pop-state")
  target_compile_definitions(mg_malloc INTERFACE MG_MALLOC_JEMALLOC=1)
elseif(NOT MG_MALLOC_USED STREQUAL "system")
  message(FATAL_ERROR "MG_MALLOC must be jemalloc or system, not ${MG_MALLOC}")
endif()
message(STATUS "morphogrid allocator: ${MG_MALLOC_USED}")

add_subdirectory(proto)
add_subdirectory(proto/idl)
add_subdirectory(worker)
add_subdirectory(coordinator)
add_subdirectory(web)
add_subdirectory(replay)
add_subdirectory(plot)
add_subdirectory(analysis)
add_subdirectory(cli)
include(MgInstall)

if(MG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# Builds the fuzz targets (MG_FUZZ) or registers their timed runs as tests.
add_subdirectory(tests/fuzz)

if(MG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
