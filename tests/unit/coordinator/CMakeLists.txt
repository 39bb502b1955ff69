# Evolution engine unit tests (coordinator/evolution), against a fake evaluator.
mg_add_test(evolution_operators_test SOURCES operators_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(evolution_tier2_test SOURCES tier2_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(evolution_genome_edit_test SOURCES genome_edit_test.cc DEPS mg_coordinator LABELS unit)
mg_add_test(evolution_ground_test SOURCES ground_test.cc ga_state_test.cc DEPS mg_coordinator LABELS unit)
