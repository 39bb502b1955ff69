#include "cli/run_summary.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace mg::cli {
namespace {

std::string fixed(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

Status print_experiment_summary(const coordinator::Store& store, std::int64_t id, std::ostream& out) {
  auto e = store.experiment(id);
  MG_RETURN_IF_ERROR(e);
  auto grounds = store.summary(id);
  MG_RETURN_IF_ERROR(grounds);
  auto rows = store.grounds(id);
  MG_RETURN_IF_ERROR(rows);
  auto pools = store.pools(id);
  MG_RETURN_IF_ERROR(pools);
  auto promotions = store.promotions(id);
  MG_RETURN_IF_ERROR(promotions);
  auto digest = store.experiment_digest(id);
  MG_RETURN_IF_ERROR(digest);

  out << "experiment " << id << " \"" << e->name << "\": " << coordinator::status_name(e->status);
  if (!e->error.empty()) out << " (" << e->error << ")";
  out << "\n";
  std::size_t width = 0;
  std::vector<int> tiers;
  for (const coordinator::GroundSummary& g : *grounds) {
    width = std::max(width, g.label.size());
    if (std::find(tiers.begin(), tiers.end(), g.tier) == tiers.end()) tiers.push_back(g.tier);
  }
  std::sort(tiers.begin(), tiers.end());
  for (int tier : tiers) {
    out << "  tier " << tier << "\n";
    for (const coordinator::GroundSummary& g : *grounds) {
      if (g.tier != tier) continue;
      out << "    " << g.label << std::string(width - g.label.size(), ' ') << "  "
          << coordinator::status_name(g.status) << ", " << g.tournaments_done << " tournaments, " << g.evaluations
          << " evaluations";
      if (g.best) {
        out << ", best " << fixed(*g.best) << ", mean " << fixed(*g.mean);
      } else {
        out << ", no valid individual";
      }
      if (!g.pool.empty()) out << ", " << g.promoted << " promoted into " << g.pool;
      if (!g.error.empty()) out << ", error: " << g.error;
      out << "\n";
    }
  }
  std::map<std::int64_t, std::string> pool_names, ground_labels;
  for (const coordinator::PoolRow& p : *pools) pool_names[p.id] = p.name;
  for (const coordinator::GroundRow& g : *rows) ground_labels[g.id] = g.label;
  if (!promotions->empty()) {
    out << "  promotions\n";
    for (const coordinator::PromotionRow& p : *promotions) {
      out << "    individual " << p.individual_id << " (fitness " << fixed(p.fitness) << ") from "
          << ground_labels[p.ground_id] << " into pool " << pool_names[p.pool_id] << "\n";
    }
  }
  out << "  digest " << digest->hex() << "\n";
  return Status::ok();
}

void print_summary_footer(const std::string& db_path, const std::vector<std::string>& figures, std::ostream& out) {
  out << "database " << db_path << "\n";
  for (const std::string& f : figures) out << "figure " << f << "\n";
  out << "more figures: `morphogrid plot --db " << db_path << " --out FILE.svg|png [--by vision|ground]`, "
      << "`morphogrid replay --db " << db_path << " --individual ID --out FILE.svg|json|html`\n";
}

}  // namespace mg::cli
