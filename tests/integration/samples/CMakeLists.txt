# The hand-designed sample creatures of experiments/genomes walk, hold their
# gait for short and long evaluations and stay valid under light (also after
# the Tier-2 vision infusion).
mg_add_test(sample_genomes_test SOURCES sample_genomes_test.cc DEPS mg_coordinator mg_worker LABELS integration)
