// Store: the writes, each one transaction.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

#include "coordinator/store/sqlite_db.h"
#include "coordinator/store/store.h"
#include "proto/genome/binary_codec.h"

namespace mg::coordinator {
namespace {

constexpr std::string_view kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

std::string with_now(std::string_view sql_before, std::string_view sql_after) {
  return std::string(sql_before) + std::string(kNow) + std::string(sql_after);
}

// The workers rows of a step evaluated by `workers` (rounds.worker's
// order): each is counted one batch, the step's evaluations shared
// equally (the remainder to the first).
Status count_workers(sqlite::Db& db, const std::vector<std::string>& workers, std::int64_t evaluations) {
  auto w = db.prepare(with_now(
      "INSERT INTO workers (name, first_seen, last_seen, batches, evaluations) VALUES (?1, " + std::string(kNow) +
          ", ",
      ", 1, ?2) ON CONFLICT (name) DO UPDATE SET last_seen = excluded.last_seen, "
      "batches = batches + 1, evaluations = evaluations + excluded.evaluations"));
  MG_RETURN_IF_ERROR(w);
  const auto n = static_cast<std::int64_t>(workers.size());
  for (std::size_t i = 0; i < workers.size(); ++i) {
    const std::int64_t share = evaluations / n + (i == 0 ? evaluations % n : 0);
    (*w)->bind(1, workers[i]).bind(2, share);
    MG_RETURN_IF_ERROR((*w)->run());
  }
  return Status::ok();
}

// Digest128::hex() into a caller's buffer: no heap string per row.
using HexDigest = std::array<char, 32>;
std::string_view hex_into(const Digest128& d, HexDigest& out) {
  constexpr char kDigits[] = "0123456789abcdef";
  for (int i = 0; i < 16; ++i) {
    out[static_cast<std::size_t>(i)] = kDigits[(d.high >> (60 - 4 * i)) & 0xF];
    out[static_cast<std::size_t>(16 + i)] = kDigits[(d.low >> (60 - 4 * i)) & 0xF];
  }
  return {out.data(), out.size()};
}

// Inserts `count` rows with multi-row INSERT statements of up to
// kRowsPerInsert rows each (far fewer statement executions than one per
// row). `head` is "INSERT INTO table (columns...)"; bind(stmt, p, row)
// binds the row's `columns` values from parameter p on. Text and bytes
// that live as long as the call may be bound with bind_static: each
// statement runs before insert_rows returns.
constexpr std::size_t kRowsPerInsert = 32;

template <typename Bind>
Status insert_rows(sqlite::Db& db, std::string_view head, int columns, std::size_t count, Bind&& bind) {
  std::string sql;  // the statement for chunks of `sql_rows` rows (all chunks but the last have as many)
  std::size_t sql_rows = 0;
  for (std::size_t first = 0; first < count;) {
    const std::size_t n = std::min(kRowsPerInsert, count - first);
    if (n != sql_rows) {
      sql.assign(head);
      sql += " VALUES ";
      for (std::size_t row = 0; row < n; ++row) {
        sql += row == 0 ? "(" : ", (";
        for (int c = 0; c < columns; ++c) sql += c == 0 ? "?" : ", ?";
        sql += ")";
      }
      sql_rows = n;
    }
    auto st = db.prepare(sql);
    MG_RETURN_IF_ERROR(st);
    for (std::size_t row = 0; row < n; ++row) {
      MG_RETURN_IF_ERROR(bind(**st, 1 + static_cast<int>(row) * columns, first + row));
    }
    MG_RETURN_IF_ERROR((*st)->run());
    first += n;
  }
  return Status::ok();
}

void bind_stat(sqlite::Stmt& s, int i, const PopulationStats& stats, double v) {
  if (stats.valid > 0) {
    s.bind(i, v);
  } else {
    s.bind_null(i);
  }
}

// The step's evaluations rows, each with its tournament and rank.
Status insert_evaluations(sqlite::Db& db, const StepRecord& r) {
  const RoundPlan& plan = r.plan;
  const StepOutcome& out = r.outcome;
  // Each item's tournament (index and record), in item order.
  std::vector<std::pair<std::int64_t, const TournamentRecord*>> item_tournament(plan.slots.size(), {-1, nullptr});
  if (!plan.census) {
    if (out.tournaments.size() != plan.tournaments.size()) {
      return Status::internal("commit_step: outcome and plan disagree on the tournament count");
    }
    std::size_t item = 0;
    for (std::size_t t = 0; t < plan.tournaments.size(); ++t) {
      for (std::size_t m = 0; m < plan.tournaments[t].slots.size() && item < item_tournament.size(); ++m) {
        item_tournament[item++] = {plan.tournaments[t].index, &out.tournaments[t]};
      }
    }
    if (item != item_tournament.size()) return Status::internal("commit_step: tournaments do not cover the plan");
  }
  std::vector<HexDigest> sim_digests(r.results.size());
  return insert_rows(
      db,
      "INSERT INTO evaluations (ground_id, step, item, individual, tournament, rank, env_seed, valid, fitness, "
      "failure, detail, sim_steps, sim_digest)",
      13, r.results.size(), [&](sqlite::Stmt& es, int p, std::size_t item) -> Status {
        const proto::EvalResult& res = r.results[item];
        const bool valid = res.valid && std::isfinite(res.fitness);
        es.bind(p, r.ground_id).bind(p + 1, r.step).bind(p + 2, static_cast<std::int64_t>(item));
        es.bind(p + 3, plan.ids[item]);
        const auto [tournament, rec] = item_tournament[item];
        if (rec != nullptr) {
          es.bind(p + 4, tournament);
          std::int64_t rank = -1;
          for (std::size_t k = 0; k < rec->ranked.size(); ++k) {
            if (rec->ranked[k].id == plan.ids[item]) rank = static_cast<std::int64_t>(k);
          }
          if (rank < 0) return Status::internal("tournament " + std::to_string(tournament) + " lacks a participant");
          es.bind(p + 5, rank);
        } else {
          es.bind_null(p + 4).bind_null(p + 5);
        }
        es.bind(p + 6, plan.batch.items[item].env_seed).bind(p + 7, valid).bind(p + 8, valid ? res.fitness : 0.0);
        es.bind_static(p + 9, proto::failure_name(res.failure)).bind_static(p + 10, res.detail).bind(p + 11, res.steps);
        es.bind_static(p + 12, hex_into(res.state_digest, sim_digests[item]));
        return Status::ok();
      });
}

Status update_ground_best(sqlite::Db& db, const StepRecord& r) {
  const RoundPlan& plan = r.plan;
  // The ground's best valid evaluation ever (ground_best): this step's
  // best (the first of equals) replaces it only when strictly fitter, so
  // ties keep the earliest, as ORDER BY fitness DESC, step, item would.
  std::optional<std::size_t> step_best;
  for (std::size_t i = 0; i < r.results.size(); ++i) {
    const proto::EvalResult& res = r.results[i];
    if (!res.valid || !std::isfinite(res.fitness)) continue;
    if (!step_best || res.fitness > r.results[*step_best].fitness) step_best = i;
  }
  if (step_best) {
    auto best = db.prepare(
        "INSERT INTO ground_best (ground_id, individual, fitness, step, item) VALUES (?1, ?2, ?3, ?4, ?5) "
        "ON CONFLICT (ground_id) DO UPDATE SET individual = excluded.individual, fitness = excluded.fitness, "
        "step = excluded.step, item = excluded.item WHERE excluded.fitness > ground_best.fitness");
    MG_RETURN_IF_ERROR(best);
    (*best)->bind(1, r.ground_id).bind(2, plan.ids[*step_best]).bind(3, r.results[*step_best].fitness);
    (*best)->bind(4, r.step).bind(5, static_cast<std::int64_t>(*step_best));
    MG_RETURN_IF_ERROR((*best)->run());
  }
  return Status::ok();
}

// The step's tournaments rows and tournament_stats rows.
Status insert_tournaments(sqlite::Db& db, const StepRecord& r) {
  const StepOutcome& out = r.outcome;
  const std::vector<TournamentRecord>& tours = out.tournaments;
  MG_RETURN_IF_ERROR(insert_rows(
      db,
      "INSERT INTO tournaments (ground_id, tournament, round, env_seed, winner, loser, offspring, operator, "
      "fell_back)",
      9, tours.size(), [&](sqlite::Stmt& ts, int p, std::size_t i) -> Status {
        const TournamentRecord& rec = tours[i];
        ts.bind(p, r.ground_id).bind(p + 1, rec.index).bind(p + 2, rec.round).bind(p + 3, rec.env_seed);
        ts.bind(p + 4, rec.ranked.front().id).bind(p + 5, rec.loser).bind(p + 6, rec.offspring);
        ts.bind_static(p + 7, operator_name(rec.op)).bind(p + 8, rec.fell_back);
        return Status::ok();
      }));
  // tournament_stats: the census's (at 0 tournaments) when it ends, then
  // one per tournament.
  const bool census_stat = out.census && out.census_done;
  return insert_rows(
      db, "INSERT INTO tournament_stats (ground_id, tournaments, evaluated, valid, best, mean)", 6,
      tours.size() + (census_stat ? 1 : 0), [&](sqlite::Stmt& ss, int p, std::size_t i) -> Status {
        const bool census_row = census_stat && i == 0;
        const std::int64_t tournaments = census_row ? 0 : tours[i - (census_stat ? 1 : 0)].index + 1;
        const PopulationStats& ps = census_row ? out.stats : tours[i - (census_stat ? 1 : 0)].stats;
        ss.bind(p, r.ground_id).bind(p + 1, tournaments).bind(p + 2, ps.evaluated).bind(p + 3, ps.valid);
        bind_stat(ss, p + 4, ps, ps.best);
        bind_stat(ss, p + 5, ps, ps.mean);
        return Status::ok();
      });
}

}  // namespace

Result<std::int64_t> Store::create_experiment(const Topology& topology, EvaluationMode evaluation) {
  std::int64_t experiment_id = 0;
  const Status s = transaction("create_experiment", [&]() -> Status {
    auto ins = db_->prepare(with_now(
        "INSERT INTO experiments (name, seed, description, topology_file, topology, topology_hash, status, "
        "evaluation, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'running', ?7, ", ")"));
    MG_RETURN_IF_ERROR(ins);
    (*ins)->bind(1, topology.name).bind(2, topology.seed).bind(3, topology.description);
    (*ins)->bind(4, topology.file).bind(5, topology.text).bind(6, topology_text_hash(topology.text));
    (*ins)->bind(7, evaluation_mode_name(evaluation));
    MG_RETURN_IF_ERROR((*ins)->run());
    experiment_id = db_->last_insert_rowid();

    std::vector<std::int64_t> pool_ids;
    auto pool = db_->prepare(
        "INSERT INTO pools (experiment_id, pool_index, name, min_members) VALUES (?1, ?2, ?3, ?4)");
    MG_RETURN_IF_ERROR(pool);
    for (std::size_t i = 0; i < topology.pools.size(); ++i) {
      const PoolDef& p = topology.pools[i];
      (*pool)->bind(1, experiment_id).bind(2, static_cast<std::int64_t>(i)).bind(3, p.name).bind(4, p.min_members);
      MG_RETURN_IF_ERROR((*pool)->run());
      pool_ids.push_back(db_->last_insert_rowid());
    }
    auto pool_id = [&](const std::string& name) -> std::optional<std::int64_t> {
      for (std::size_t i = 0; i < topology.pools.size(); ++i) {
        if (topology.pools[i].name == name) return pool_ids[i];
      }
      return std::nullopt;
    };

    auto ground = db_->prepare(
        "INSERT INTO grounds (experiment_id, ground_index, replica, name, label, tier, task, seed, population, "
        "tournaments, tournament_size, round_size, eval_seconds, vision, source_pool_id, promotion_pool_id, "
        "promotion_best, promotion_threshold, status) VALUES "
        "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, 'waiting')");
    MG_RETURN_IF_ERROR(ground);
    for (const GroundInstance& inst : expand_instances(topology)) {
      const GroundDef& g = topology.grounds[static_cast<std::size_t>(inst.ground)];
      sqlite::Stmt& st = **ground;
      st.bind(1, experiment_id).bind(2, inst.ground).bind(3, inst.replica).bind(4, g.name).bind(5, inst.label);
      st.bind(6, g.tier).bind(7, proto::task_name(g.spec.task.kind)).bind(8, inst.seed);
      st.bind(9, g.spec.population).bind(10, g.spec.tournaments).bind(11, g.spec.tournament_size);
      st.bind(12, effective_round_size(g.spec)).bind(13, g.spec.task.eval_seconds).bind(14, format_vision_list(g.spec.vision));
      const auto source = pool_id(g.source_pool);
      const auto promote = pool_id(g.promotion.pool);
      if (source) st.bind(15, *source); else st.bind_null(15);
      if (promote) st.bind(16, *promote); else st.bind_null(16);
      if (g.promotion.best) st.bind(17, *g.promotion.best); else st.bind_null(17);
      if (g.promotion.threshold) st.bind(18, *g.promotion.threshold); else st.bind_null(18);
      MG_RETURN_IF_ERROR(st.run());
    }
    return Status::ok();
  });
  MG_RETURN_IF_ERROR(s);
  return experiment_id;
}

StateRow state_row(const GaState& state, bool with_digest) {
  StateRow row;
  row.ground_key = state.ground_key;
  row.census_passes = state.census_passes;
  row.rounds = state.rounds;
  row.tournaments = state.tournaments;
  row.next_id = state.next_id;
  row.snapshot = encode_snapshot(state);
  if (with_digest) row.digest = population_digest(state).hex();
  return row;
}

Result<StepRecord> step_record(std::int64_t ground_id, std::int64_t step, const Ground& ground, RoundPlan plan,
                               std::vector<proto::EvalResult> results, StepOutcome outcome) {
  const GaState& state = ground.state();
  StepRecord r;
  r.ground_id = ground_id;
  r.step = step;
  r.finished = ground.finished();
  r.births.reserve(outcome.births.size());
  for (const Birth& b : outcome.births) {
    const auto slot = static_cast<std::size_t>(b.slot);
    if (b.slot < 0 || slot >= state.population.size() || state.population[slot].id != b.id) {
      return Status::internal("step " + std::to_string(step) + ": birth of individual " + std::to_string(b.id) +
                              " is not in slot " + std::to_string(b.slot) + " of the state");
    }
    const std::span<const std::uint8_t> genome = ground.encoded_genome(b.slot);
    r.births.push_back({b.id, b.slot, state.population[slot].lineage, {genome.begin(), genome.end()}});
  }
  r.state = state_row(state, r.finished);
  r.plan = std::move(plan);
  r.results = std::move(results);
  r.outcome = std::move(outcome);
  return r;
}

Status Store::insert_individuals(std::int64_t ground_id, std::span<const NewIndividual> individuals,
                                 std::int64_t step) {
  return insert_rows(
      *db_,
      "INSERT INTO individuals (ground_id, individual, genome, parent_a, parent_b, operator, birth_tournament, "
      "born_step, slot)",
      9, individuals.size(), [&](sqlite::Stmt& s, int p, std::size_t i) -> Status {
        const NewIndividual& ind = individuals[i];
        s.bind(p, ground_id).bind(p + 1, ind.id).bind_static(p + 2, std::span<const std::uint8_t>(ind.genome));
        if (ind.lineage.parent_a != 0) s.bind(p + 3, ind.lineage.parent_a); else s.bind_null(p + 3);
        if (ind.lineage.parent_b != 0) s.bind(p + 4, ind.lineage.parent_b); else s.bind_null(p + 4);
        s.bind_static(p + 5, operator_name(ind.lineage.op));
        if (ind.lineage.birth_tournament >= 0) s.bind(p + 6, ind.lineage.birth_tournament); else s.bind_null(p + 6);
        s.bind(p + 7, step).bind(p + 8, ind.slot);
        return Status::ok();
      });
}

// The snapshot only (ga_state.h encode_snapshot): genomes and lineages are
// in `individuals`, written once at birth. The population digest, which
// needs every genome, is written with the finishing step only.
Status Store::write_state(std::int64_t ground_id, std::int64_t step, const StateRow& state) {
  auto st = db_->prepare(
      "INSERT INTO ground_states (ground_id, step, rng_key, census_passes, rounds, tournaments, next_id, state, "
      "state_digest) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) ON CONFLICT (ground_id) DO UPDATE SET "
      "step = excluded.step, rng_key = excluded.rng_key, census_passes = excluded.census_passes, "
      "rounds = excluded.rounds, tournaments = excluded.tournaments, next_id = excluded.next_id, "
      "state = excluded.state, state_digest = excluded.state_digest");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id).bind(2, step).bind(3, state.ground_key).bind(4, state.census_passes);
  s.bind(5, state.rounds).bind(6, state.tournaments).bind(7, state.next_id);
  s.bind(8, std::span<const std::uint8_t>(state.snapshot));
  if (!state.digest.empty()) s.bind(9, state.digest); else s.bind_null(9);
  return s.run();
}

Status Store::start_ground(const GroundStart& start) { return start_grounds({&start, 1}); }

Status Store::start_grounds(std::span<const GroundStart> starts) {
  return transaction("start_ground", [&]() -> Status {
    for (const GroundStart& start : starts) {
      MG_ASSERT(start.state != nullptr, "start_ground without a state");
      const std::vector<Individual>& members = start.state->population;
      MG_ASSERT(start.genomes.empty() || start.genomes.size() == members.size(),
                "start_ground: one encoded genome per slot");
      auto up = db_->prepare(with_now(
          "UPDATE grounds SET status = 'running', seed_promotion_id = ?2, started_at = ",
          " WHERE id = ?1 AND status = 'waiting'"));
      MG_RETURN_IF_ERROR(up);
      (*up)->bind(1, start.ground_id);
      if (start.seed_promotion) (*up)->bind(2, *start.seed_promotion); else (*up)->bind_null(2);
      MG_RETURN_IF_ERROR((*up)->run());
      if (db_->changes() != 1) {
        return Status::invalid_argument("ground " + std::to_string(start.ground_id) + " is not waiting");
      }
      std::vector<NewIndividual> population;
      population.reserve(members.size());
      for (std::size_t slot = 0; slot < members.size(); ++slot) {
        const Individual& ind = members[slot];
        population.push_back({ind.id, static_cast<int>(slot), ind.lineage,
                              start.genomes.empty() ? proto::encode_genome(ind.genome) : start.genomes[slot]});
      }
      MG_RETURN_IF_ERROR(insert_individuals(start.ground_id, population, 0));
      MG_RETURN_IF_ERROR(write_state(start.ground_id, 0, state_row(*start.state, false)));
    }
    return Status::ok();
  });
}

Status Store::commit_step(const StepRecord& r) { return commit_steps({&r, 1}); }

Status Store::commit_steps(std::span<const StepRecord> records) {
  return transaction("commit_step", [&]() -> Status {
    for (std::size_t i = 0; i < records.size(); ++i) {
      // A ground's state row is written by its last step in the group: the
      // one that is current when the transaction commits.
      bool last_of_ground = true;
      for (std::size_t j = i + 1; j < records.size(); ++j) {
        if (records[j].ground_id == records[i].ground_id) last_of_ground = false;
      }
      MG_RETURN_IF_ERROR(write_step(records[i], last_of_ground));
    }
    return Status::ok();
  });
}

Status Store::write_step(const StepRecord& r, bool with_state) {
  MG_ASSERT(r.results.size() == r.plan.slots.size(), "commit_step: one result per plan item");
  // rounds.worker, and the names of the workers rows it counts in.
  std::optional<std::string> worker_text;
  std::vector<std::string> workers;
  if (!r.workers.empty()) {
    auto text = encode_worker_list(r.workers);
    if (!text.ok()) {
      return text.status().with_context("ground " + std::to_string(r.ground_id) + " step " + std::to_string(r.step));
    }
    worker_text = std::move(text).value();
    workers = std::move(decode_worker_list(*worker_text)).value();
  }
  const RoundPlan& plan = r.plan;
  const StepOutcome& out = r.outcome;
  auto ground = db_->prepare(with_now(
      "UPDATE grounds SET steps = ?2, tournaments_done = ?3, evaluations = evaluations + ?4, "
      "status = CASE WHEN ?5 THEN 'finished' ELSE status END, "
      "finished_at = CASE WHEN ?5 THEN ", " ELSE finished_at END "
      "WHERE id = ?1 AND status = 'running' AND steps = ?2 - 1"));
  MG_RETURN_IF_ERROR(ground);
  (*ground)->bind(1, r.ground_id).bind(2, r.step).bind(3, r.state.tournaments);
  (*ground)->bind(4, static_cast<std::int64_t>(r.results.size())).bind(5, r.finished);
  MG_RETURN_IF_ERROR((*ground)->run());
  if (db_->changes() != 1) {
    return Status::invalid_argument("ground " + std::to_string(r.ground_id) + ": step " +
                                    std::to_string(r.step) + " does not follow a running ground's last step");
  }

  auto round = db_->prepare(with_now(
      "INSERT INTO rounds (ground_id, step, kind, number, evaluations, best, mean, worker, committed_at) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ", ")"));
  MG_RETURN_IF_ERROR(round);
  sqlite::Stmt& rs = **round;
  rs.bind(1, r.ground_id).bind(2, r.step).bind(3, plan.census ? "census" : "round").bind(4, plan.number);
  rs.bind(5, static_cast<std::int64_t>(r.results.size()));
  bind_stat(rs, 6, out.stats, out.stats.best);
  bind_stat(rs, 7, out.stats, out.stats.mean);
  if (worker_text) rs.bind(8, *worker_text); else rs.bind_null(8);
  MG_RETURN_IF_ERROR(rs.run());

  MG_RETURN_IF_ERROR(insert_evaluations(*db_, r));
  MG_RETURN_IF_ERROR(update_ground_best(*db_, r));
  MG_RETURN_IF_ERROR(insert_tournaments(*db_, r));

  MG_RETURN_IF_ERROR(insert_individuals(r.ground_id, r.births, r.step));
  if (with_state) MG_RETURN_IF_ERROR(write_state(r.ground_id, r.step, r.state));

  if (r.finished) {
    auto promo = db_->prepare(
        "INSERT INTO promotions (pool_id, ground_id, individual, rank, fitness) VALUES (?1, ?2, ?3, ?4, ?5)");
    MG_RETURN_IF_ERROR(promo);
    for (const NewPromotion& p : r.promotions) {
      (*promo)->bind(1, p.pool_id).bind(2, r.ground_id).bind(3, p.individual).bind(4, p.rank).bind(5, p.fitness);
      MG_RETURN_IF_ERROR((*promo)->run());
    }
  }
  if (!workers.empty()) MG_RETURN_IF_ERROR(count_workers(*db_, workers, static_cast<std::int64_t>(r.results.size())));
  return Status::ok();
}

Status Store::fail_ground(std::int64_t ground_id, std::string_view error) {
  return transaction("fail_ground", [&]() -> Status {
    auto st = db_->prepare(with_now("UPDATE grounds SET status = 'failed', error = ?2, finished_at = ",
                                    " WHERE id = ?1 AND status IN ('waiting', 'running')"));
    MG_RETURN_IF_ERROR(st);
    (*st)->bind(1, ground_id).bind(2, error);
    return (*st)->run();
  });
}

Status Store::set_experiment_status(std::int64_t id, ExperimentStage status, std::string_view error) {
  return transaction("set_experiment_status", [&]() -> Status {
    auto st = db_->prepare(with_now(
        "UPDATE experiments SET status = ?2, error = ?3, finished_at = CASE WHEN ?2 = 'running' THEN NULL ELSE ",
        " END WHERE id = ?1"));
    MG_RETURN_IF_ERROR(st);
    (*st)->bind(1, id).bind(2, status_name(status));
    if (error.empty()) (*st)->bind_null(3); else (*st)->bind(3, error);
    MG_RETURN_IF_ERROR((*st)->run());
    if (db_->changes() != 1) return Status::not_found("no experiment with id " + std::to_string(id));
    return Status::ok();
  });
}

Status Store::cancel_experiment(std::int64_t id) {
  return transaction("cancel_experiment", [&]() -> Status {
    auto g = db_->prepare(with_now("UPDATE grounds SET status = 'cancelled', finished_at = ",
                                   " WHERE experiment_id = ?1 AND status IN ('waiting', 'running')"));
    MG_RETURN_IF_ERROR(g);
    (*g)->bind(1, id);
    MG_RETURN_IF_ERROR((*g)->run());
    auto e = db_->prepare(with_now("UPDATE experiments SET status = 'cancelled', finished_at = ",
                                   " WHERE id = ?1 AND status = 'running'"));
    MG_RETURN_IF_ERROR(e);
    (*e)->bind(1, id);
    return (*e)->run();
  });
}

}  // namespace mg::coordinator
