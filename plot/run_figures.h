// The figures `morphogrid run` draws next to the database for every
// experiment that has ended (docs/cli.md "run"): the fitness figure
// (fitness_figure.h) as <db stem>-fitness.svg and a time-lapse of the best
// creature of its highest tier (timelapse.h) as <db stem>-best-tier<N>.svg
// (<db stem>-<experiment>-... with several experiments). The creature is
// the best valid evaluation of the experiment's highest tier (ties: the
// earlier ground); no time-lapse when that tier has none.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coordinator/store/store.h"

namespace mg::plot {

struct RunFigures {
  std::vector<std::string> written;   // "PATH  (what it shows)" per figure written
  std::vector<std::string> problems;  // why a figure was not written, one line each
};

// Draws experiment `id`'s figures (`name`: its name; `several`: the run has
// more than one experiment) and appends to `out`. A figure that cannot be
// drawn is a problem, not an error: the others are still drawn.
void draw_run_figures(const coordinator::Store& store, std::int64_t id, const std::string& name, bool several,
                      const std::string& db_path, RunFigures& out);

}  // namespace mg::plot
