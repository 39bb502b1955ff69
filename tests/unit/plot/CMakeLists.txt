# plot/: the fitness figure's cairo drawing (fitness_figure.cc,
# fitness_panel.cc) on hand-made figures.
mg_add_test(plot_draw_test SOURCES plot_draw_test.cc DEPS mg_plot mg_coordinator LABELS unit)
mg_add_test(plot_assessment_figure_test SOURCES assessment_figure_test.cc DEPS mg_plot mg_test_support LABELS unit)
