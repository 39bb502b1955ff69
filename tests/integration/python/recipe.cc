#include "tests/integration/python/recipe.h"

#include <regex>
#include <sstream>

namespace mg::testing {
namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The FILE of a `<!-- recipe: FILE -->` line, or "".
std::string marker_file(const std::string& line) {
  static const std::regex marker(R"(^<!-- recipe: (\S+) -->\s*$)");
  std::smatch m;
  return std::regex_match(line, m, marker) ? m[1].str() : "";
}

std::optional<double> number_or_none(const std::ssub_match& m) {
  if (!m.matched) return std::nullopt;
  return std::stod(m.str());
}

bool parse_ground(const std::string& line, Report& r) {
  static const std::regex ground(
      R"(^ground (\d+) \[([^\]]*)\] (\S+): (\w+), (\d+)/(\d+) tournaments, )"
      R"((?:best (\S+) mean (\S+)|no valid individual)(?:, best ever (?:individual (\d+) fitness (\S+)|none))?$)");
  std::smatch m;
  if (!std::regex_match(line, m, ground)) return false;
  GroundLine g;
  g.experiment = std::stoll(m[1]);
  g.experiment_name = m[2];
  g.label = m[3];
  g.state = m[4];
  g.done = std::stoll(m[5]);
  g.total = std::stoll(m[6]);
  g.best = number_or_none(m[7]);
  g.mean = number_or_none(m[8]);
  if (m[9].matched) g.best_ever_individual = std::stoll(m[9]);
  g.best_ever = number_or_none(m[10]);
  r.grounds.push_back(g);
  return true;
}

bool parse_promotion(const std::string& line, Report& r) {
  static const std::regex promotion(
      R"(^promotion (\d+) pool (\S+) from (\S+): individual (\d+) rank (\d+) fitness (\S+)$)");
  std::smatch m;
  if (!std::regex_match(line, m, promotion)) return false;
  r.promotions.push_back({std::stoll(m[1]), m[2], m[3], std::stoll(m[4]), std::stoi(m[5]), std::stod(m[6])});
  return true;
}

bool parse_worker(const std::string& line, Report& r) {
  static const std::regex worker(R"(^worker (\S+) \((\S+)\): (\w+), \d+ processes, (\d+) creatures evaluated$)");
  std::smatch m;
  if (!std::regex_match(line, m, worker)) return false;
  r.workers.push_back({m[1], m[2], m[3], std::stoll(m[4])});
  return true;
}

}  // namespace

Recipes extract_recipes(const std::string& markdown) {
  Recipes out;
  std::istringstream in(markdown);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& what) {
    out.files.clear();
    out.error = "line " + std::to_string(number) + ": " + what;
    return out;
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string file = marker_file(line);
    if (file.empty()) continue;
    if (out.files.count(file) != 0) return fail("recipe " + file + " is marked twice");
    if (!std::getline(in, line) || (++number, !starts_with(line, "```"))) {
      return fail("recipe " + file + ": no ``` fence on the line after its marker");
    }
    std::string body;
    bool closed = false;
    while (std::getline(in, line)) {
      ++number;
      if (line == "```") {
        closed = true;
        break;
      }
      body += line + "\n";
    }
    if (!closed) return fail("recipe " + file + ": its block has no closing ```");
    out.files[file] = body;
  }
  return out;
}

Report parse_report(const std::string& out) {
  Report r;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (!parse_ground(line, r) && !parse_promotion(line, r) && !parse_worker(line, r)) r.unparsed.push_back(line);
  }
  return r;
}

}  // namespace mg::testing
