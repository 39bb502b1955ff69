# The libFuzzer targets (docs/reliability.md, "Fuzzing"). Added by the
# top-level CMakeLists.txt in two roles:
#
# - MG_FUZZ=ON with clang (the `fuzz` preset, build/fuzz): builds fuzz_<input>
#   for every input the system decodes, plus fuzz_make_seeds (the generated
#   seed corpora). Every library is compiled with -fsanitize=fuzzer-no-link,
#   address,undefined (top-level CMakeLists.txt), so the code under test is
#   instrumented; the targets link -fsanitize=fuzzer. `fuzz_all` builds the
#   targets.
# - otherwise, with the test suite: registers a timed run of every target
#   over its corpus, run from the fuzz build (MG_FUZZ_BINARY_DIR):
#   fuzz_<input>_short (labels integration, fuzz; MG_FUZZ_SHORT_SECONDS each)
#   and fuzz_<input>_long (labels slow, fuzz; MG_FUZZ_LONG_SECONDS each).
#   Without the fuzz build a run is skipped (exit 77), or fails when
#   MG_REQUIRE_FUZZ=1; `deploy/local/test.sh --all` builds it first.
set(MG_FUZZ_INPUTS genome_json genome_binary topology db_rows wire)
set(MG_FUZZ_DEPS_genome_json mg_proto)
set(MG_FUZZ_DEPS_genome_binary mg_proto)
set(MG_FUZZ_DEPS_topology mg_coordinator_topology)
set(MG_FUZZ_DEPS_db_rows mg_coordinator_store mg_coordinator_evolution mg_proto)
set(MG_FUZZ_DEPS_wire mg_wire mg_coordinator_transport mg_coordinator_status mg_coordinator_scheduler mg_coordinator_experiment
    mg_coordinator_store mg_worker_service mg_messages mg_proto)
set(MG_FUZZ_DICT_genome_json genome.dict)
set(MG_FUZZ_DICT_topology topology.dict)
set(MG_FUZZ_DICT_db_rows db_rows.dict)

if(MG_FUZZ_ACTIVE)
  add_custom_target(fuzz_all)
  foreach(input IN LISTS MG_FUZZ_INPUTS)
    add_executable(fuzz_${input} fuzz_${input}.cc)
    target_include_directories(fuzz_${input} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(fuzz_${input} PRIVATE ${MG_FUZZ_DEPS_${input}})
    target_link_options(fuzz_${input} PRIVATE -fsanitize=fuzzer)
    mg_target_warnings(fuzz_${input})
    add_dependencies(fuzz_all fuzz_${input})
  endforeach()
  # Not part of fuzz_all: run by hand when a seed format changes.
  add_executable(fuzz_make_seeds make_seeds.cc)
  target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_make_seeds PRIVATE ${MG_FUZZ_DEPS_wire} mg_coordinator_evolution)
  mg_target_warnings(fuzz_make_seeds)
  return()
endif()

if(NOT MG_BUILD_TESTS)
  return()
endif()
set(MG_FUZZ_BINARY_DIR "${PROJECT_SOURCE_DIR}/build/fuzz" CACHE PATH
    "The fuzz build (preset fuzz) whose fuzz_* targets the fuzz tests run")
set(MG_FUZZ_SHORT_SECONDS 12 CACHE STRING "Seconds each fuzz target runs in the default suite")
set(MG_FUZZ_LONG_SECONDS 300 CACHE STRING "Seconds each fuzz target runs in the slow suite")
foreach(input IN LISTS MG_FUZZ_INPUTS)
  set(dict "")
  if(MG_FUZZ_DICT_${input})
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${MG_FUZZ_DICT_${input}})
  endif()
  foreach(kind short long)
    string(TOUPPER ${kind} KIND)
    set(seconds ${MG_FUZZ_${KIND}_SECONDS})
    add_test(NAME fuzz_${input}_${kind}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${MG_FUZZ_BINARY_DIR}/tests/fuzz/fuzz_${input}
                     ${CMAKE_CURRENT_SOURCE_DIR}/${input}_corpus ${seconds}
                     ${PROJECT_BINARY_DIR}/fuzz-artifacts/${input} ${dict})
    if(kind STREQUAL "short")
      set(labels "integration;fuzz")
    else()
      set(labels "slow;fuzz")
    endif()
    math(EXPR timeout "${seconds} + 120")
    set_tests_properties(fuzz_${input}_${kind} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
  endforeach()
endforeach()
