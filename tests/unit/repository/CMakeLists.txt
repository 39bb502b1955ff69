# The repository stands alone: no file mentions documents outside it, and the
# relative Markdown links of README.md and docs/ lead to files and headings
# that exist. Reads the source tree (MG_SOURCE_DIR); links nothing of ours.
mg_add_test(repository_self_contained_test SOURCES self_contained_test.cc LABELS unit)
