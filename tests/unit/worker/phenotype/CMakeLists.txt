mg_add_test(phenotype_test SOURCES phenotype_test.cc DEPS mg_worker_phenotype LABELS unit)
