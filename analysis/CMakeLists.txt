# analysis: the statistics of a study's comparison (docs/statistics.md):
# descriptive statistics, Student-t intervals, Mann-Whitney U, A12,
# Wilcoxon signed-rank, Holm, bootstrap intervals. Pure functions, no I/O;
# depends on proto only (Status, the seeded Rng).
file(GLOB MG_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mg_library(mg_analysis SOURCES ${MG_ANALYSIS_SOURCES} DEPS mg_proto)
