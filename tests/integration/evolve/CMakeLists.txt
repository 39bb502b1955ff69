# `morphogrid evolve` end to end (needs the morphogrid executable: MG_CLI).
mg_add_test(evolve_cli_test SOURCES evolve_cli_test.cc
            DEPS mg_cli mg_coordinator mg_worker mg_test_support nlohmann_json::nlohmann_json LABELS integration
            TIMEOUT 300)
add_dependencies(evolve_cli_test morphogrid)
# The evolution-works acceptance runs: minutes, so labelled slow.
mg_add_test(evolve_acceptance_test SOURCES evolve_acceptance_test.cc
            DEPS mg_test_support nlohmann_json::nlohmann_json LABELS slow TIMEOUT 2400)
add_dependencies(evolve_acceptance_test morphogrid)
