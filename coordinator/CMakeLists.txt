# coordinator: one static library per part (folder), each stating what it
# depends on; docs/boundaries.md has the table of which part may include
# which, and tests/boundaries checks the sources against it. Never includes
# worker/. mg_coordinator brings every part, for the code that wires a
# process (cli/), the tests and the benchmarks.
set(MG_COORDINATOR_PARTS evolution topology store experiment scheduler status transport dashboard figures)
foreach(part IN LISTS MG_COORDINATOR_PARTS)
  add_subdirectory(${part})
endforeach()

add_library(mg_coordinator INTERFACE)
list(TRANSFORM MG_COORDINATOR_PARTS PREPEND mg_coordinator_ OUTPUT_VARIABLE MG_COORDINATOR_TARGETS)
target_link_libraries(mg_coordinator INTERFACE ${MG_COORDINATOR_TARGETS})

# service/: the coordinator process of `run` and `coordinator` (its own target, mg_service).
add_subdirectory(service)
