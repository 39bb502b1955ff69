# analysis/: the statistics library against published, hand-computed and
# scipy-computed values, brute-force enumeration and invariances.
mg_add_test(analysis_test SOURCES distributions_test.cc statistics_test.cc rank_tests_test.cc bootstrap_test.cc
            DEPS mg_analysis LABELS unit TIMEOUT 60)
