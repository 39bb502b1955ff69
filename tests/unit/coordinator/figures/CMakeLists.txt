# The fitness figure's data (coordinator/figures): grouping, step-wise grid,
# envelopes and axis ticks on hand-made grounds and curves; no drawing.
mg_add_test(figures_fitness_series_test SOURCES fitness_series_test.cc axis_ticks_test.cc
            DEPS mg_coordinator LABELS unit)
# Its cairo drawing (cli/plot_cairo.cc, cli/plot_panel.cc, compiled in here
# as in the morphogrid binary) on hand-made figures.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mg_add_test(figures_plot_draw_test
            SOURCES plot_draw_test.cc ${PROJECT_SOURCE_DIR}/cli/plot_cairo.cc ${PROJECT_SOURCE_DIR}/cli/plot_panel.cc
            DEPS mg_coordinator PkgConfig::CAIRO LABELS unit)
