# plot: figure drawing, the only part that links cairo (Debian
# libcairo2-dev): the fitness figure (from coordinator/figures' data) and
# the time-lapse of a replay (replay/), as SVG and PNG, and the figures
# `morphogrid run` writes next to its database.
file(GLOB MG_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mg_library(mg_plot SOURCES ${MG_PLOT_SOURCES} DEPS mg_replay mg_coordinator mg_proto PkgConfig::CAIRO)
target_link_libraries(mg_plot PRIVATE mg_web)
