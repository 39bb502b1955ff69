# The fitness figure's data (coordinator/figures): grouping, step-wise grid,
# envelopes and axis ticks on hand-made grounds and curves; no drawing.
mg_add_test(figures_fitness_series_test SOURCES fitness_series_test.cc axis_ticks_test.cc
            DEPS mg_coordinator LABELS unit)
