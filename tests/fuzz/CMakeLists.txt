# libFuzzer targets, built only with -DMG_BUILD_FUZZ=ON and a clang compiler
# (this folder is added with every tests/ CMakeLists, so it must do nothing
# otherwise). The target compiles the proto sources itself so that the code
# under test carries the fuzzer's coverage instrumentation and ASan/UBSan.
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DCMAKE_C_COMPILER=clang-14 -DMG_BUILD_FUZZ=ON
#   cmake --build build/fuzz --target genome_decode_fuzz
#   build/fuzz/tests/fuzz/genome_decode_fuzz -dict=tests/fuzz/genome.dict \
#         -max_total_time=60 CORPUS_DIR tests/fuzz/genome_corpus
option(MG_BUILD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT MG_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "MG_BUILD_FUZZ needs clang (got ${CMAKE_CXX_COMPILER_ID}); fuzz targets skipped")
  return()
endif()

file(GLOB MG_FUZZ_PROTO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/*.cc
     ${PROJECT_SOURCE_DIR}/proto/genome/*.cc)
add_executable(genome_decode_fuzz genome_decode_fuzz.cc ${MG_FUZZ_PROTO_SOURCES})
target_include_directories(genome_decode_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(genome_decode_fuzz PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH)
target_compile_options(genome_decode_fuzz PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_link_options(genome_decode_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
mg_target_warnings(genome_decode_fuzz)
