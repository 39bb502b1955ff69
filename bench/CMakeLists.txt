# Google Benchmark programs; run with --benchmark_format=json.
# What the runtime benchmarks share: workers spawned from the program itself,
# the whole coordinator on them, standalone replays (support/runtime_rig.h).
add_library(mg_bench_rig STATIC support/runtime_rig.cc)
target_include_directories(mg_bench_rig PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mg_bench_rig PUBLIC mg_service mg_coordinator mg_worker mg_proto benchmark::benchmark)
target_compile_definitions(mg_bench_rig PRIVATE MG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mg_target_warnings(mg_bench_rig)

file(GLOB MG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${MG_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE mg_bench_rig mg_service mg_coordinator mg_worker mg_proto benchmark::benchmark mg_malloc)
  target_compile_definitions(${name} PRIVATE MG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mg_target_warnings(${name})
endforeach()
