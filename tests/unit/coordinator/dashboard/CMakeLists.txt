# The dashboard's grouped view (coordinator/dashboard/ground_groups.h) on
# hand-made status models and curves.
mg_add_test(dashboard_groups_test SOURCES ground_groups_test.cc DEPS mg_coordinator LABELS unit)
