# worker: the evaluator library and the worker service, one static library
# per part (folder), each stating what it depends on; docs/boundaries.md
# has the table of which part may include which, and tests/boundaries
# checks the sources against it. Never includes coordinator/. mg_worker
# brings every part.
set(MG_WORKER_PARTS brain phenotype vision physics eval service transport)
foreach(part IN LISTS MG_WORKER_PARTS)
  add_subdirectory(${part})
endforeach()

add_library(mg_worker INTERFACE)
list(TRANSFORM MG_WORKER_PARTS PREPEND mg_worker_ OUTPUT_VARIABLE MG_WORKER_TARGETS)
target_link_libraries(mg_worker INTERFACE ${MG_WORKER_TARGETS})
