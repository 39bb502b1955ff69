mg_add_test(eval_determinism_test SOURCES determinism_test.cc DEPS mg_worker LABELS integration)
# 10,000 random genomes take about 25 s on one core (RelWithDebInfo), under
# the ~90 s that would move them to the slow label.
mg_add_test(eval_robustness_test SOURCES robustness_test.cc DEPS mg_worker LABELS integration TIMEOUT 900)
