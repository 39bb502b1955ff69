# The check of the boundaries between the parts (docs/boundaries.md): it
# reads the tables of that file and every source file of the tree, so it
# runs as a unit test and needs nothing built but itself.
mg_add_test(boundaries_test SOURCES boundaries_test.cc boundaries.cc DEPS mg_proto LABELS unit)
