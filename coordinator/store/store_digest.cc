// Store: the content digest (docs/schema.md "Digest"). A canonical ordered
// walk over what an experiment computed; database ids, timestamps, worker
// names, timings and simulation details (steps, state digests) are left
// out, so the digest is the same whatever ran it, how often it was
// restarted and what else shares the file.
#include "coordinator/store/sqlite_db.h"
#include "coordinator/store/store.h"

namespace mg::coordinator {
namespace {

// Hashes every column of every row of `s` (already bound) in order; NULL
// and each SQLite type get their own tag, and the section name and row
// count frame the rows, so different contents never hash alike by layout.
Status hash_rows(sqlite::Stmt& s, Digest& d, std::string_view section) {
  d.str(section);
  std::uint64_t rows = 0;
  const int columns = s.columns();
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    ++rows;
    for (int c = 0; c < columns; ++c) {
      switch (s.col_type(c)) {
        case SQLITE_INTEGER: d.u64(1).i64(s.col_int(c)); break;
        case SQLITE_FLOAT: d.u64(2).f64(s.col_double(c)); break;
        case SQLITE_TEXT: d.u64(3).str(s.col_text(c)); break;
        case SQLITE_BLOB: {
          const std::vector<std::uint8_t> b = s.col_blob(c);
          d.u64(4).u64(b.size()).bytes(b);
          break;
        }
        default: d.u64(0); break;  // NULL
      }
    }
  }
  s.reset();
  d.u64(rows);
  return Status::ok();
}

// The walk, one query per section. Ground-local ids (individual, step,
// tournament) are part of the content; row ids are not.
constexpr std::string_view kExperimentSql = "SELECT seed FROM experiments WHERE id = ?1";
constexpr std::string_view kPoolsSql =
    "SELECT pool_index, name, min_members FROM pools WHERE experiment_id = ?1 ORDER BY pool_index";
constexpr std::string_view kGroundsSql =
    "SELECT g.ground_index, g.replica, g.name, g.tier, g.task, g.seed, g.population, g.tournaments, "
    "g.tournament_size, g.round_size, g.eval_seconds, g.vision, sp.pool_index, pp.pool_index, "
    "g.promotion_best, g.promotion_threshold, g.status, sg.ground_index, sg.replica, s.individual, s.rank "
    "FROM grounds g LEFT JOIN pools sp ON sp.id = g.source_pool_id LEFT JOIN pools pp ON pp.id = g.promotion_pool_id "
    "LEFT JOIN promotions s ON s.id = g.seed_promotion_id LEFT JOIN grounds sg ON sg.id = s.ground_id "
    "WHERE g.experiment_id = ?1 ORDER BY g.ground_index, g.replica";
constexpr std::string_view kGroundIdsSql =
    "SELECT id FROM grounds WHERE experiment_id = ?1 ORDER BY ground_index, replica";
constexpr std::string_view kIndividualsSql =
    "SELECT individual, genome, parent_a, parent_b, operator, birth_tournament, born_step, slot "
    "FROM individuals WHERE ground_id = ?1 ORDER BY individual";
constexpr std::string_view kEvaluationsSql =
    "SELECT step, item, individual, tournament, rank, env_seed, valid, fitness "
    "FROM evaluations WHERE ground_id = ?1 ORDER BY step, item";
constexpr std::string_view kTournamentsSql =
    "SELECT tournament, round, env_seed, winner, loser, offspring, operator, fell_back "
    "FROM tournaments WHERE ground_id = ?1 ORDER BY tournament";
constexpr std::string_view kStatsSql =
    "SELECT tournaments, evaluated, valid, best, mean FROM tournament_stats WHERE ground_id = ?1 "
    "ORDER BY tournaments";
constexpr std::string_view kPromotionsSql =
    "SELECT p.pool_index, g.ground_index, g.replica, pr.rank, pr.individual, pr.fitness "
    "FROM promotions pr JOIN pools p ON p.id = pr.pool_id JOIN grounds g ON g.id = pr.ground_id "
    "WHERE p.experiment_id = ?1 ORDER BY p.pool_index, g.ground_index, g.replica, pr.rank";

}  // namespace

Result<Digest128> Store::experiment_digest(std::int64_t id) const {
  const auto guard = lock();
  MG_RETURN_IF_ERROR(experiment(id));
  Digest d;
  d.str("morphogrid experiment digest v1");
  auto section = [&](std::string_view sql, std::int64_t key, std::string_view name) -> Status {
    auto st = db_->prepare(sql);
    MG_RETURN_IF_ERROR(st);
    (*st)->bind(1, key);
    return hash_rows(**st, d, name);
  };
  MG_RETURN_IF_ERROR(section(kExperimentSql, id, "experiment"));
  MG_RETURN_IF_ERROR(section(kPoolsSql, id, "pools"));
  MG_RETURN_IF_ERROR(section(kGroundsSql, id, "grounds"));
  std::vector<std::int64_t> ground_ids;
  {
    auto st = db_->prepare(kGroundIdsSql);
    MG_RETURN_IF_ERROR(st);
    (*st)->bind(1, id);
    for (;;) {
      auto row = (*st)->step();
      MG_RETURN_IF_ERROR(row);
      if (!*row) break;
      ground_ids.push_back((*st)->col_int(0));
    }
    (*st)->reset();
  }
  for (std::int64_t g : ground_ids) {
    MG_RETURN_IF_ERROR(section(kIndividualsSql, g, "individuals"));
    MG_RETURN_IF_ERROR(section(kEvaluationsSql, g, "evaluations"));
    MG_RETURN_IF_ERROR(section(kTournamentsSql, g, "tournaments"));
    MG_RETURN_IF_ERROR(section(kStatsSql, g, "tournament_stats"));
  }
  MG_RETURN_IF_ERROR(section(kPromotionsSql, id, "promotions"));
  return d.finish();
}

Result<Digest128> Store::digest() const {
  const auto guard = lock();
  auto all = experiments();
  MG_RETURN_IF_ERROR(all);
  if (all->size() == 1) return experiment_digest(all->front().id);
  Digest d;
  d.str("morphogrid database digest v1").u64(all->size());
  for (const ExperimentRow& e : *all) {
    auto one = experiment_digest(e.id);
    MG_RETURN_IF_ERROR(one);
    d.u64(one->high).u64(one->low);
  }
  return d.finish();
}

}  // namespace mg::coordinator
