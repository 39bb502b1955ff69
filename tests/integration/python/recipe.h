// docs/python.md as a test reads it: the code blocks marked
// `<!-- recipe: FILE -->` (the marker on the line before the opening
// fence), and the lines its scripts print.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mg::testing {

// FILE -> the block's text (the lines between the fences, each with its
// newline). Errors: a marker not followed at once by a fence, a block
// without its closing fence, or a FILE marked twice: an error naming the
// line (1-based) instead of a map.
struct Recipes {
  std::map<std::string, std::string> files;
  std::string error;  // empty when the page is well formed
};
Recipes extract_recipes(const std::string& markdown);

// One `ground ...` line of mg_cluster.py or mg_db.py.
struct GroundLine {
  long long experiment = 0;
  std::string experiment_name;
  std::string label;
  std::string state;
  long long done = 0;
  long long total = 0;
  std::optional<double> best;  // none: "no valid individual"
  std::optional<double> mean;
  // mg_db.py only: the best evaluation ever (individual id, fitness).
  std::optional<long long> best_ever_individual;
  std::optional<double> best_ever;
};

// One `promotion ...` line.
struct PromotionLine {
  long long experiment = 0;
  std::string pool;
  std::string ground;
  long long individual = 0;
  int rank = 0;
  double fitness = 0;
};

// One `worker ...` line (mg_cluster.py).
struct WorkerLine {
  std::string name;
  std::string id;
  std::string state;
  long long creatures = 0;
};

struct Report {
  std::vector<GroundLine> grounds;
  std::vector<PromotionLine> promotions;
  std::vector<WorkerLine> workers;
  std::vector<std::string> unparsed;  // lines of none of these forms
};
Report parse_report(const std::string& out);

}  // namespace mg::testing
