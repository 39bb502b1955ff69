// Grounds grouped by name and group curves (ground_groups.h).
#include "coordinator/dashboard/ground_groups.h"

#include <algorithm>
#include <set>
#include <utility>

namespace mg::coordinator {
namespace {

// Adds one replica's row to its group.
void add_member(GroundGroup& group, const GroundStatusRow& g, std::size_t index) {
  if (group.members.empty()) {
    group.tier = g.tier;
    group.task = g.task;
    group.vision = g.vision;
    group.source_pool = g.source_pool;
    group.promotion_pool = g.promotion_pool;
  }
  group.members.push_back(index);
  ++group.states[g.state];
  group.tournaments_done += g.tournaments_done;
  group.tournaments_total += g.tournaments_total;
  if (g.evaluations) group.evaluations += *g.evaluations;
  if (g.seed_individual) ++group.seeded;
  if (g.best) {
    ++group.with_best;
    if (!group.best || *g.best > *group.best) {
      group.best = g.best;
      group.best_label = g.label;
    }
  }
}

// The sorted union of the curves' tournaments values.
std::vector<std::int64_t> tournament_values(const std::vector<std::vector<CurvePoint>>& curves) {
  std::set<std::int64_t> values;
  for (const auto& curve : curves) {
    for (const CurvePoint& p : curve) values.insert(p.tournaments);
  }
  return {values.begin(), values.end()};
}

// max_points of `values` (all of them when there are no more), evenly
// spaced by index, the first and the last kept.
std::vector<std::int64_t> thinned(std::vector<std::int64_t> values, std::size_t max_points) {
  max_points = std::max<std::size_t>(max_points, 2);
  if (values.size() <= max_points) return values;
  // Index i * (n - 1) / (m - 1), rounded: strictly increasing because n > m.
  const std::size_t last = values.size() - 1;
  std::vector<std::int64_t> out;
  out.reserve(max_points);
  for (std::size_t i = 0; i < max_points; ++i) {
    out.push_back(values[(i * last + (max_points - 1) / 2) / (max_points - 1)]);
  }
  return out;
}

}  // namespace

std::optional<double> median_of(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2.0;
}

std::string group_state(const GroundGroup& group) {
  auto count = [&](const char* state) {
    const auto it = group.states.find(state);
    return it == group.states.end() ? 0 : it->second;
  };
  for (const char* state : {"running", "waiting", "failed", "cancelled"}) {
    if (count(state) > 0) return state;
  }
  return "finished";
}

std::vector<GroundGroup> group_grounds(const ExperimentStatus& experiment) {
  std::vector<GroundGroup> groups;
  std::map<std::string, std::size_t, std::less<>> index_of;  // name -> groups index
  std::map<std::string, std::size_t, std::less<>> group_of_label;
  for (std::size_t i = 0; i < experiment.grounds.size(); ++i) {
    const GroundStatusRow& g = experiment.grounds[i];
    auto [it, inserted] = index_of.try_emplace(g.name, groups.size());
    if (inserted) {
      GroundGroup group;
      group.name = g.name;
      for (const char* state : kGroundStates) group.states[state] = 0;
      groups.push_back(std::move(group));
    }
    add_member(groups[it->second], g, i);
    group_of_label[g.label] = it->second;
  }
  for (const PromotionStatus& p : experiment.promotions) {
    if (auto it = group_of_label.find(p.from_ground); it != group_of_label.end()) ++groups[it->second].promotions;
  }
  for (GroundGroup& group : groups) {
    std::vector<double> bests;
    for (std::size_t i : group.members) {
      if (experiment.grounds[i].best) bests.push_back(*experiment.grounds[i].best);
    }
    group.median = median_of(std::move(bests));
  }
  return groups;
}

std::vector<GroupCurvePoint> group_curve(const std::vector<std::vector<CurvePoint>>& curves, std::size_t max_points) {
  const std::vector<std::int64_t> at = thinned(tournament_values(curves), max_points);
  std::vector<GroupCurvePoint> out;
  out.reserve(at.size());
  // One cursor per curve: both the curves and `at` ascend.
  std::vector<std::size_t> cursor(curves.size(), 0);
  for (const std::int64_t t : at) {
    GroupCurvePoint point;
    point.tournaments = t;
    std::vector<double> bests, means;
    for (std::size_t c = 0; c < curves.size(); ++c) {
      const auto& curve = curves[c];
      std::size_t& k = cursor[c];
      while (k < curve.size() && curve[k].tournaments < t) ++k;
      if (k == curve.size() || curve[k].tournaments != t) continue;
      ++point.replicas;
      if (curve[k].best) bests.push_back(*curve[k].best);
      if (curve[k].mean) means.push_back(*curve[k].mean);
    }
    point.valid = static_cast<int>(bests.size());
    if (!bests.empty()) {
      point.best_min = *std::min_element(bests.begin(), bests.end());
      point.best_max = *std::max_element(bests.begin(), bests.end());
    }
    point.best_median = median_of(std::move(bests));
    point.mean_median = median_of(std::move(means));
    out.push_back(point);
  }
  return out;
}

}  // namespace mg::coordinator
