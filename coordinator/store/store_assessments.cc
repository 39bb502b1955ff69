// Store: assessments (`morphogrid assess`, docs/schema.md "assessments").
// Written by `assess` alone, in one transaction each, and left out of the
// digest: an assessment is a measurement of stored individuals, not part
// of what the experiment computed.
#include <optional>
#include <string>

#include "coordinator/store/sqlite_db.h"
#include "coordinator/store/store.h"

namespace mg::coordinator {
namespace {

void bind_optional(sqlite::Stmt& s, int i, const std::optional<double>& v) {
  if (v) {
    s.bind(i, *v);
  } else {
    s.bind_null(i);
  }
}

std::optional<double> optional_double(const sqlite::Stmt& s, int col) {
  if (s.is_null(col)) return std::nullopt;
  return s.col_double(col);
}

}  // namespace

Status Store::write_assessment(const AssessmentRow& row) {
  return transaction("write assessment", [&]() -> Status {
    auto old = db_->prepare(
        "SELECT id FROM assessments WHERE ground_id = ?1 AND individual = ?2 AND placements = ?3 AND seed = ?4");
    MG_RETURN_IF_ERROR(old);
    (*old)->bind(1, row.ground_id).bind(2, row.individual).bind(3, row.placements).bind(4, row.seed);
    auto found = (*old)->step();
    MG_RETURN_IF_ERROR(found);
    if (*found) {
      const std::int64_t id = (*old)->col_int(0);
      (*old)->reset();
      auto del_p = db_->prepare("DELETE FROM assessment_placements WHERE assessment_id = ?1");
      MG_RETURN_IF_ERROR(del_p);
      MG_RETURN_IF_ERROR((*del_p)->bind(1, id).run());
      auto del = db_->prepare("DELETE FROM assessments WHERE id = ?1");
      MG_RETURN_IF_ERROR(del);
      MG_RETURN_IF_ERROR((*del)->bind(1, id).run());
    } else {
      (*old)->reset();
    }
    auto ins = db_->prepare(
        "INSERT INTO assessments (ground_id, individual, placements, seed, valid, mean, sd, ci_low, ci_high, level, "
        "tournament_fitness, assessed_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, "
        "strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))");
    MG_RETURN_IF_ERROR(ins);
    sqlite::Stmt& s = **ins;
    s.bind(1, row.ground_id).bind(2, row.individual).bind(3, row.placements).bind(4, row.seed).bind(5, row.valid);
    bind_optional(s, 6, row.mean);
    bind_optional(s, 7, row.sd);
    bind_optional(s, 8, row.ci_low);
    bind_optional(s, 9, row.ci_high);
    s.bind(10, row.level);
    bind_optional(s, 11, row.tournament_fitness);
    MG_RETURN_IF_ERROR(s.run());
    const std::int64_t id = db_->last_insert_rowid();
    auto p = db_->prepare(
        "INSERT INTO assessment_placements (assessment_id, placement, env_seed, valid, fitness, failure) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    MG_RETURN_IF_ERROR(p);
    for (const AssessmentPlacement& a : row.by_placement) {
      (*p)->bind(1, id).bind(2, a.placement).bind(3, a.env_seed).bind(4, a.valid).bind(5, a.fitness).bind(6, a.failure);
      MG_RETURN_IF_ERROR((*p)->run());
    }
    return Status::ok();
  });
}

Result<std::vector<AssessmentRow>> Store::assessments(std::int64_t experiment) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT a.id, a.ground_id, a.individual, a.placements, a.seed, a.valid, a.mean, a.sd, a.ci_low, a.ci_high, "
      "a.level, a.tournament_fitness, a.assessed_at FROM assessments a JOIN grounds g ON g.id = a.ground_id "
      "WHERE g.experiment_id = ?1 ORDER BY g.ground_index, g.replica, a.individual, a.placements, a.seed");
  MG_RETURN_IF_ERROR(st);
  auto pl = db_->prepare(
      "SELECT placement, env_seed, valid, fitness, failure FROM assessment_placements WHERE assessment_id = ?1 "
      "ORDER BY placement");
  MG_RETURN_IF_ERROR(pl);
  sqlite::Stmt& s = **st;
  s.bind(1, experiment);
  std::vector<AssessmentRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    AssessmentRow a;
    a.ground_id = s.col_int(1);
    a.individual = s.col_u64(2);
    a.placements = static_cast<int>(s.col_int(3));
    a.seed = s.col_u64(4);
    a.valid = static_cast<int>(s.col_int(5));
    a.mean = optional_double(s, 6);
    a.sd = optional_double(s, 7);
    a.ci_low = optional_double(s, 8);
    a.ci_high = optional_double(s, 9);
    a.level = s.col_double(10);
    a.tournament_fitness = optional_double(s, 11);
    a.assessed_at = s.col_text(12);
    sqlite::Stmt& p = **pl;
    p.bind(1, s.col_int(0));
    for (;;) {
      auto prow = p.step();
      MG_RETURN_IF_ERROR(prow);
      if (!*prow) break;
      a.by_placement.push_back({static_cast<int>(p.col_int(0)), p.col_u64(1), p.col_int(2) != 0, p.col_double(3),
                                p.col_text(4)});
    }
    p.reset();
    out.push_back(std::move(a));
  }
  s.reset();
  return out;
}

}  // namespace mg::coordinator
