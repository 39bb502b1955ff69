#include "coordinator/status/status_text.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace mg::coordinator {

namespace {

std::string fitness(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f", *v);
  return buf;
}

std::string fitness(double v) { return fitness(std::optional<double>(v)); }

template <typename T>
std::string known(const std::optional<T>& v) {
  if (!v) return "?";
  if constexpr (std::is_same_v<T, std::string>) {
    return v->empty() ? "-" : *v;
  } else {
    return std::to_string(*v);
  }
}

// "svd,svaz", "-" for none, "?" when unknown.
std::string vision_text(const std::optional<VisionList>& vision) {
  if (!vision) return "?";
  return vision->empty() ? "-" : format_vision_list(*vision);
}

// A plain text table: columns padded to their widest cell.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  bool empty() const { return rows_.size() == 1; }
  std::string str(const std::string& indent) const {
    std::vector<std::size_t> width;
    for (const auto& row : rows_) {
      if (width.size() < row.size()) width.resize(row.size(), 0);
      for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    }
    std::string out;
    for (const auto& row : rows_) {
      std::string line = indent;
      for (std::size_t c = 0; c < row.size(); ++c) {
        line += row[c];
        if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
      }
      out += line + "\n";
    }
    return out;
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

std::string seed_text(const GroundStatusRow& g) {
  if (!g.seed_individual) return g.tier && *g.tier == 1 ? "random" : (g.tier ? "-" : "?");
  return "#" + std::to_string(g.seed_individual->individual) + " of " + g.seed_individual->ground + " (" +
         g.seed_individual->pool + ")";
}

std::string promotion_line(const ExperimentStatus& e, const PromotionStatus& p) {
  return "[" + e.name + "] " + p.from_ground + " -> pool " + p.pool + ": individual #" +
         std::to_string(p.individual) + " rank " + std::to_string(p.rank) + " fitness " + fitness(p.fitness);
}

std::string tournaments(const GroundStatusRow& g) {
  return std::to_string(g.tournaments_done) + "/" + std::to_string(g.tournaments_total);
}

}  // namespace

std::string progress_bar(std::int64_t done, std::int64_t total, int width) {
  const double frac = total > 0 ? std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(frac * width + 0.5);
  char pct[16];
  std::snprintf(pct, sizeof pct, "%4d%%", static_cast<int>(frac * 100.0 + 0.5));
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(width - filled), '-') + "]" + pct;
}

std::string status_text(const StatusReport& report) {
  std::ostringstream out;
  out << "source: " << report.source;
  if (report.database) out << " " << *report.database;
  out << "\n";
  if (report.experiments.empty()) out << "\nno experiments\n";
  for (const ExperimentStatus& e : report.experiments) {
    out << "\nexperiment " << e.id << " \"" << e.name << "\": " << e.status;
    if (e.seed) out << ", seed " << *e.seed;
    if (e.evaluation) out << ", evaluation " << evaluation_mode_name(*e.evaluation);
    out << "\n";
    if (e.evaluation == EvaluationMode::kStandIn) out << "  " << kStandInNote << "\n";

    // Tiers: grounds per tier and their progress.
    std::map<std::string, std::tuple<int, int, std::int64_t, std::int64_t>> tiers;  // grounds, finished, done, total
    for (const GroundStatusRow& g : e.grounds) {
      auto& [n, finished, done, total] = tiers[g.tier ? "tier " + std::to_string(*g.tier) : "tier ?"];
      ++n;
      finished += g.state == "finished" ? 1 : 0;
      done += g.tournaments_done;
      total += g.tournaments_total;
    }
    Table tier_table({"tier", "grounds", "finished", "tournaments"});
    for (const auto& [name, t] : tiers) {
      tier_table.add({name, std::to_string(std::get<0>(t)), std::to_string(std::get<1>(t)),
                      std::to_string(std::get<2>(t)) + "/" + std::to_string(std::get<3>(t))});
    }
    out << "  tiers\n" << tier_table.str("    ");

    Table grounds({"ground", "tier", "task", "vision", "state", "tournaments", "best", "mean", "seed", "promotes to"});
    for (const GroundStatusRow& g : e.grounds) {
      grounds.add({g.label, known(g.tier), known(g.task), vision_text(g.vision), g.state, tournaments(g), fitness(g.best),
                   fitness(g.mean), seed_text(g), g.promotion_pool.value_or("-")});
    }
    out << "  grounds\n" << grounds.str("    ");
    for (const GroundStatusRow& g : e.grounds) {
      if (g.state == "failed" && !g.message.empty()) out << "    " << g.label << " failed: " << g.message << "\n";
    }

    out << "  pools\n";
    if (e.pools.empty()) out << "    (none)\n";
    for (const PoolStatus& p : e.pools) {
      out << "    " << p.name << ": " << p.members.size() << " members\n";
      Table members({"individual", "from", "rank", "fitness"});
      for (const PoolMember& m : p.members) {
        members.add({"#" + std::to_string(m.individual), m.ground, std::to_string(m.rank), fitness(m.fitness)});
      }
      if (!members.empty()) out << members.str("      ");
    }

    out << "  promotions: " << e.promotions.size() << "\n";
    Table promotions({"individual", "from", "pool", "rank", "fitness"});
    for (const PromotionStatus& p : e.promotions) {
      promotions.add({"#" + std::to_string(p.individual), p.from_ground, p.pool, std::to_string(p.rank),
                      fitness(p.fitness)});
    }
    if (!promotions.empty()) out << promotions.str("    ");
  }

  out << "\nworkers: " << report.workers.size() << "\n";
  Table workers({"worker", "alive", "busy", "evaluations", "eval/s", "last seen"});
  for (const WorkerStatusRow& w : report.workers) {
    const auto yes_no = [](const std::optional<bool>& b) { return b ? (*b ? "yes" : "no") : "?"; };
    char rate[48] = "?";
    if (w.evaluations_per_s) std::snprintf(rate, sizeof rate, "%.1f", *w.evaluations_per_s);
    workers.add({w.name, yes_no(w.alive), yes_no(w.busy), std::to_string(w.evaluations), rate, w.last_seen});
  }
  if (!workers.empty()) out << workers.str("  ");
  if (report.source == "cluster") {
    out << "\ncoordinators: " << report.coordinators.size() << "\n";
    Table coordinators({"coordinator", "security", "refused", "evaluations", "batches", "re-issued", "workers lost",
                        "messages rejected"});
    Table rejected({"coordinator", "message", "kind", "count"});
    for (const CoordinatorStatusRow& c : report.coordinators) {
      const std::string name = c.host + ":" + std::to_string(c.pid);
      std::uint64_t total = 0;
      for (const proto::RejectionCount& r : c.rejected) {
        total += r.count;
        rejected.add({name, r.message, r.kind, std::to_string(r.count)});
      }
      coordinators.add({name, c.secured ? "on" : "off",
                        c.secured ? std::to_string(c.participants_refused) : "-", std::to_string(c.evaluations),
                        std::to_string(c.batches_completed), std::to_string(c.batches_reissued),
                        std::to_string(c.workers_lost), std::to_string(total)});
    }
    if (!coordinators.empty()) out << coordinators.str("  ");
    if (!rejected.empty()) out << "\nrejected messages (the first of each kind is in the coordinator's log):\n"
                               << rejected.str("  ");
  }
  return out.str();
}

std::vector<StatusChange> status_changes(const StatusReport& before, const StatusReport& after) {
  using PromotionKey = std::tuple<std::int64_t, std::string, std::string, std::int64_t>;
  std::set<PromotionKey> seen;
  std::map<std::pair<std::int64_t, std::string>, std::string> states;
  std::map<std::int64_t, std::string> statuses;
  for (const ExperimentStatus& e : before.experiments) {
    statuses[e.id] = e.status;
    for (const PromotionStatus& p : e.promotions) seen.insert({e.id, p.pool, p.from_ground, p.individual});
    for (const GroundStatusRow& g : e.grounds) states[{e.id, g.label}] = g.state;
  }
  std::vector<StatusChange> changes;
  for (const ExperimentStatus& e : after.experiments) {
    for (const GroundStatusRow& g : e.grounds) {
      auto it = states.find({e.id, g.label});
      if (it != states.end() && it->second == g.state) continue;
      std::string text = "[" + e.name + "] " + g.label + ": " + (it == states.end() ? "" : it->second + " -> ") +
                         g.state + ", " + tournaments(g) + " tournaments, best " + fitness(g.best);
      changes.push_back({StatusChange::Kind::kGround, std::move(text)});
    }
    for (const PromotionStatus& p : e.promotions) {
      if (seen.count({e.id, p.pool, p.from_ground, p.individual}) != 0) continue;
      changes.push_back({StatusChange::Kind::kPromotion, "promotion " + promotion_line(e, p)});
    }
    auto st = statuses.find(e.id);
    if (st == statuses.end() || st->second != e.status) {
      if (e.status != "running") {
        changes.push_back({StatusChange::Kind::kExperiment, "[" + e.name + "] experiment " + e.status});
      }
    }
  }
  return changes;
}

std::string watch_screen(const StatusReport& report, const std::deque<std::string>& recent, std::size_t fresh_from,
                         int width) {
  width = std::max(width, 40);
  std::size_t label_width = 6;
  for (const ExperimentStatus& e : report.experiments) {
    for (const GroundStatusRow& g : e.grounds) label_width = std::max(label_width, g.label.size());
  }
  label_width = std::min<std::size_t>(label_width, 24);
  // Besides the label and the bar a line takes about 66 columns (tier,
  // percentage, counts, state, best, mean).
  const int bar = std::clamp(width - static_cast<int>(label_width) - 66, 10, 50);
  std::ostringstream out;
  out << "morphogrid watch: " << report.source;
  if (report.database) out << " " << *report.database;
  out << "\n";
  if (report.experiments.empty()) out << "\nwaiting for experiments...\n";
  for (const ExperimentStatus& e : report.experiments) {
    out << "\nexperiment " << e.id << " \"" << e.name << "\": " << e.status << "\n";
    for (const GroundStatusRow& g : e.grounds) {
      std::string label = g.label.substr(0, label_width);
      label.resize(label_width, ' ');
      char line[256];
      std::snprintf(line, sizeof line, "  %s  T%s  %s %9s  %-9s best %-9s mean %s", label.c_str(),
                    known(g.tier).c_str(), progress_bar(g.tournaments_done, g.tournaments_total, bar).c_str(),
                    tournaments(g).c_str(), g.state.c_str(), fitness(g.best).c_str(), fitness(g.mean).c_str());
      out << line << "\n";
    }
  }
  out << "\nlatest promotions\n";
  if (recent.empty()) out << "  (none yet)\n";
  for (std::size_t i = 0; i < recent.size(); ++i) out << (i >= fresh_from ? "  NEW " : "      ") << recent[i] << "\n";
  std::size_t alive = 0;
  std::size_t busy = 0;
  for (const WorkerStatusRow& w : report.workers) {
    alive += w.alive.value_or(false) ? 1 : 0;
    busy += w.busy.value_or(false) ? 1 : 0;
  }
  out << "\nworkers: " << report.workers.size();
  if (report.source == "cluster") out << " (" << alive << " alive, " << busy << " busy)";
  out << "\n";
  return out.str();
}

}  // namespace mg::coordinator
