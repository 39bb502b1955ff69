// Store: opening, schema checks and the reads. Writes are in
// store_write.cc, the digest in store_digest.cc.
#include "coordinator/store/store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_db.h"
#include "proto/genome/binary_codec.h"
#include "proto/worker_name.h"

namespace mg::coordinator {
namespace {

template <typename E, std::size_t N>
std::optional<E> parse_enum(std::string_view text, const std::string_view (&names)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == text) return static_cast<E>(i);
  }
  return std::nullopt;
}

constexpr std::string_view kExperimentStage[] = {"running", "finished", "failed", "cancelled"};
constexpr std::string_view kGroundStage[] = {"waiting", "running", "finished", "failed", "cancelled"};

// The workers of a step as encode_worker_list stores them: sorted, distinct.
std::vector<std::string> sorted_workers(std::span<const std::string> workers) {
  std::vector<std::string> out(workers.begin(), workers.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// "path: table row N: message": a row this build cannot read back.
Status corrupt(const std::string& path, std::string_view table, std::int64_t row, std::string_view message) {
  return Status::corruption(path + ": " + std::string(table) + " row " + std::to_string(row) + ": " +
                            std::string(message));
}

}  // namespace

std::string_view status_name(ExperimentStage s) { return kExperimentStage[static_cast<int>(s)]; }
std::string_view status_name(GroundStage s) { return kGroundStage[static_cast<int>(s)]; }

Result<std::string> encode_worker_list(std::span<const std::string> workers) {
  if (workers.empty()) return Status::invalid_argument("rounds.worker: no workers");
  std::string text;
  const std::vector<std::string> sorted = sorted_workers(workers);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    MG_RETURN_IF_ERROR(proto::check_worker_id("rounds.worker[" + std::to_string(i) + "]", sorted[i]));
    if (i > 0) text += ',';
    text += sorted[i];
  }
  return text;
}

Result<std::vector<std::string>> decode_worker_list(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; start <= text.size(); ++i) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string item(text.substr(start, comma - start));
    const std::string where = "rounds.worker[" + std::to_string(i) + "]";
    const Status s = proto::check_worker_id(where, item);
    if (!s.is_ok()) return Status::corruption(s.message());
    if (!out.empty() && !(out.back() < item)) {
      return Status::corruption(where + ": '" + item + "' is not after '" + out.back() +
                                "' (the list is sorted, without repeats)");
    }
    out.push_back(std::move(item));
    start = comma + 1;
  }
  return out;
}

std::string topology_text_hash(std::string_view text) {
  Digest d;
  d.str(text);
  return d.finish().hex();
}

const ExperimentRow* find_stored_experiment(const std::vector<ExperimentRow>& rows,
                                            std::string_view name, std::string_view text) {
  const std::string hash = topology_text_hash(text);
  const ExperimentRow* found = nullptr;
  for (const ExperimentRow& e : rows) {  // in id order
    if (e.name != name || e.topology_hash != hash) continue;
    if (found == nullptr || found->status != ExperimentStage::kRunning) found = &e;
  }
  return found;
}

Store::Store(std::unique_ptr<sqlite::Db> db, std::string path, int lock_fd, bool read_only)
    : db_(std::move(db)), path_(std::move(path)), lock_fd_(lock_fd), read_only_(read_only) {}

Store::~Store() {
  db_.reset();  // close SQLite before dropping the lock (closing any fd drops POSIX locks)
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

Result<std::unique_ptr<Store>> Store::open(const std::string& path, Mode mode, Sync sync, Check check) {
  const bool read_only = mode == Mode::kReadOnly;
  int fd = -1;
  if (read_only) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      return Status::not_found(path + ": no such database (" + std::strerror(errno) + ")");
    }
  } else {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return Status::io_error(path + ": cannot open the database: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return Status::io_error(path + ": the database is open for writing by another process " +
                              "(a running coordinator?); it has one writer at a time");
    }
  }
  Result<std::unique_ptr<sqlite::Db>> db = sqlite::Db::open(path, read_only);
  if (!db.ok()) {
    if (fd >= 0) ::close(fd);
    return db.status();
  }
  std::unique_ptr<Store> store(new Store(std::move(db).value(), path, fd, read_only));
  MG_RETURN_IF_ERROR(store->db_->exec("PRAGMA busy_timeout = 10000;"));
  // The schema is checked before anything is changed (WAL mode is a
  // change), and so is the file: a damaged one is never resumed (a step
  // built on a row read wrong would be committed as if it were right).
  if (check == Check::kVerify) MG_RETURN_IF_ERROR(store->verify_length());
  MG_RETURN_IF_ERROR(store->check_schema(read_only));
  if (check == Check::kVerify) MG_RETURN_IF_ERROR(store->verify());
  if (!read_only) {
    MG_RETURN_IF_ERROR(store->db_->exec(sync == Sync::kFull ? "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL;"
                                                            : "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;"));
    // The writer's page cache holds the indices that every step inserts
    // into (64 MiB), and the WAL is copied back every 8,000 pages (32 MiB)
    // rather than 1,000, so pages that many steps rewrite are copied once
    // (docs/performance.md, "Runtime").
    MG_RETURN_IF_ERROR(store->db_->exec("PRAGMA cache_size = -65536; PRAGMA wal_autocheckpoint = 8000;"));
  }
  MG_RETURN_IF_ERROR(store->db_->exec("PRAGMA foreign_keys = ON;"));
  return store;
}

Status Store::check_schema(bool read_only) {
  // The first read of the file: SQLite refusing it is bad input (exit 2)
  // unless the file system refused the read (exit 1).
  auto unreadable = [this](const Status& s) {
    if (s.code() == Status::Code::kIoError) return s;
    std::string why = s.message();
    if (why.rfind(path_ + ": ", 0) == 0) why.erase(0, path_.size() + 2);
    return Status::invalid_argument(path_ + ": not a SQLite database, or the database is damaged: " + why);
  };
  auto objects = db_->prepare("SELECT count(*) FROM sqlite_master");
  if (!objects.ok()) return unreadable(objects.status());
  auto has = (*objects)->step();
  if (!has.ok()) return unreadable(has.status());
  const std::int64_t count = (*objects)->col_int(0);
  (*objects)->reset();
  if (count == 0) {
    if (read_only) return Status::invalid_argument(path_ + ": empty file, not a morphogrid database");
    return transaction("create schema", [&] { return db_->exec(schema_sql()); });
  }
  auto app = db_->prepare("PRAGMA application_id");
  MG_RETURN_IF_ERROR(app);
  MG_RETURN_IF_ERROR((*app)->step());
  const std::int64_t id = (*app)->col_int(0);
  (*app)->reset();
  if (id != kApplicationId) {
    return Status::invalid_argument(path_ + ": not a morphogrid database (application_id " + std::to_string(id) +
                                    ", expected " + std::to_string(kApplicationId) + ")");
  }
  auto version = db_->prepare("SELECT value FROM meta WHERE key = 'schema_version'");
  if (!version.ok()) {
    return Status::invalid_argument(path_ + ": morphogrid database without a meta table: " +
                                    version.status().message());
  }
  auto row = (*version)->step();
  MG_RETURN_IF_ERROR(row);
  const std::string v = *row ? (*version)->col_text(0) : "";
  (*version)->reset();
  if (v != std::to_string(kSchemaVersion)) {
    const bool newer = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos && v.size() < 10 &&
                       std::stoi(v) > kSchemaVersion;
    return Status::invalid_argument(path_ + ": database schema version " + (v.empty() ? "(none)" : v) +
                                    "; this build of morphogrid reads version " + std::to_string(kSchemaVersion) +
                                    (newer ? " (the file was written by a newer morphogrid)" : "") +
                                    " (docs/schema.md)");
  }
  // PRAGMA user_version holds the same number (schema.cc); a file where
  // they differ was changed by something else.
  auto user = db_->prepare("PRAGMA user_version");
  MG_RETURN_IF_ERROR(user);
  MG_RETURN_IF_ERROR((*user)->step());
  const std::int64_t user_version = (*user)->col_int(0);
  (*user)->reset();
  if (user_version != kSchemaVersion) {
    return Status::invalid_argument(path_ + ": PRAGMA user_version is " + std::to_string(user_version) +
                                    " but meta.schema_version is " + v + "; this build of morphogrid reads version " +
                                    std::to_string(kSchemaVersion) + " (docs/schema.md)");
  }
  return Status::ok();
}

Status Store::transaction(std::string_view what, const std::function<Status()>& body) {
  const auto guard = lock();
  if (read_only_) return Status::internal(path_ + ": " + std::string(what) + ": the store is read-only");
  if (Status begun = db_->exec("BEGIN IMMEDIATE"); !begun.is_ok()) return write_failed(what, begun);
  Status s = body();
  if (s.is_ok()) {
    if (hook_) hook_(what);
    s = db_->exec("COMMIT");
    if (s.is_ok()) return s;
  }
  // SQLite may have rolled back already (after SQLITE_FULL or an I/O
  // error); then this fails, and the body's error is the one to report.
  const Status rollback = db_->exec("ROLLBACK");
  (void)rollback;
  return write_failed(what, s);
}

Status Store::write_failed(std::string_view what, const Status& s) const {
  std::string rest = s.message();
  if (rest.rfind(path_ + ": ", 0) == 0) rest.erase(0, path_.size() + 2);
  std::string text = path_ + ": " + std::string(what) + ": " + rest;
  // The file system refused the write (full, read-only, I/O error): the
  // transaction was rolled back whole, so the file holds every commit
  // before it, and the cure is outside morphogrid.
  if (s.code() == Status::Code::kIoError) {
    text += "; the database keeps every earlier commit: make room on its file system (or make it writable "
            "again), then run the same command to resume";
  }
  return s.with_message(std::move(text));
}

Result<std::vector<ExperimentRow>> Store::experiments() const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT id, name, seed, topology_file, topology, topology_hash, status, coalesce(error, ''), evaluation "
      "FROM experiments ORDER BY id");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  std::vector<ExperimentRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    ExperimentRow e;
    e.id = s.col_int(0);
    e.name = s.col_text(1);
    e.seed = s.col_u64(2);
    e.topology_file = s.col_text(3);
    e.topology = s.col_text(4);
    e.topology_hash = s.col_text(5);
    const auto status = parse_enum<ExperimentStage>(s.col_text(6), kExperimentStage);
    if (!status) return corrupt(path_, "experiments", e.id, "status: unknown value \"" + s.col_text(6) + "\"");
    e.status = *status;
    e.error = s.col_text(7);
    const auto evaluation = parse_evaluation_mode(s.col_text(8));
    if (!evaluation) return corrupt(path_, "experiments", e.id, "evaluation: unknown value \"" + s.col_text(8) + "\"");
    e.evaluation = *evaluation;
    out.push_back(std::move(e));
  }
  s.reset();
  return out;
}

Result<ExperimentRow> Store::experiment(std::int64_t id) const {
  const auto guard = lock();
  auto all = experiments();
  MG_RETURN_IF_ERROR(all);
  for (ExperimentRow& e : *all) {
    if (e.id == id) return std::move(e);
  }
  return Status::not_found(path_ + ": no experiment with id " + std::to_string(id));
}

Result<std::vector<GroundRow>> Store::grounds(std::int64_t experiment) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT id, experiment_id, ground_index, replica, label, tier, seed, status, coalesce(error, ''), "
      "seed_promotion_id, steps, tournaments_done, evaluations, name, task, vision, tournaments, source_pool_id, "
      "promotion_pool_id FROM grounds WHERE experiment_id = ?1 "
      "ORDER BY ground_index, replica");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, experiment);
  std::vector<GroundRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    GroundRow g;
    g.id = s.col_int(0);
    g.experiment_id = s.col_int(1);
    g.ground_index = static_cast<int>(s.col_int(2));
    g.replica = static_cast<int>(s.col_int(3));
    g.label = s.col_text(4);
    g.tier = static_cast<int>(s.col_int(5));
    g.seed = s.col_u64(6);
    const auto status = parse_enum<GroundStage>(s.col_text(7), kGroundStage);
    if (!status) return corrupt(path_, "grounds", g.id, "status: unknown value \"" + s.col_text(7) + "\"");
    g.status = *status;
    g.error = s.col_text(8);
    if (!s.is_null(9)) g.seed_promotion = s.col_int(9);
    g.steps = s.col_int(10);
    g.tournaments_done = s.col_int(11);
    g.evaluations = s.col_int(12);
    g.name = s.col_text(13);
    g.task = s.col_text(14);
    auto vision = parse_vision_list(s.col_text(15));
    if (!vision.ok()) return corrupt(path_, "grounds", g.id, vision.status().message());
    g.vision = std::move(vision).value();
    g.tournaments_total = s.col_int(16);
    if (!s.is_null(17)) g.source_pool_id = s.col_int(17);
    if (!s.is_null(18)) g.promotion_pool_id = s.col_int(18);
    out.push_back(std::move(g));
  }
  s.reset();
  return out;
}

Result<std::vector<PoolRow>> Store::pools(std::int64_t experiment) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT id, pool_index, name, min_members FROM pools WHERE experiment_id = ?1 ORDER BY pool_index");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, experiment);
  std::vector<PoolRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    out.push_back({s.col_int(0), static_cast<int>(s.col_int(1)), s.col_text(2), static_cast<int>(s.col_int(3))});
  }
  s.reset();
  return out;
}

Result<std::vector<PromotionRow>> Store::promotions(std::int64_t experiment) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT pr.id, pr.pool_id, pr.ground_id, pr.individual, pr.rank, pr.fitness, i.id FROM promotions pr "
      "JOIN pools p ON p.id = pr.pool_id JOIN grounds g ON g.id = pr.ground_id "
      "LEFT JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual "
      "WHERE p.experiment_id = ?1 ORDER BY p.pool_index, g.ground_index, g.replica, pr.rank");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, experiment);
  std::vector<PromotionRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    if (s.is_null(6)) {
      return corrupt(path_, "promotions", s.col_int(0), "individual " + std::to_string(s.col_u64(3)) +
                                                     " of ground " + std::to_string(s.col_int(2)) + " is not stored");
    }
    out.push_back({s.col_int(0), s.col_int(1), s.col_int(2), s.col_u64(3), s.col_int(6),
                   static_cast<int>(s.col_int(4)), s.col_double(5)});
  }
  s.reset();
  return out;
}

Result<proto::Genome> Store::genome(std::int64_t ground_id, std::uint64_t individual) const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT id, genome FROM individuals WHERE ground_id = ?1 AND individual = ?2");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id).bind(2, individual);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  if (!*row) {
    return Status::not_found(path_ + ": no individual " + std::to_string(individual) + " in ground " +
                             std::to_string(ground_id));
  }
  const std::int64_t id = s.col_int(0);
  const std::vector<std::uint8_t> bytes = s.col_blob(1);
  s.reset();
  Result<proto::Genome> g = proto::decode_genome(bytes);
  if (!g.ok()) return corrupt(path_, "individuals", id, "genome: " + g.status().message());
  return g;
}

Result<std::optional<StoredState>> Store::ground_state(std::int64_t ground_id) const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT step, state FROM ground_states WHERE ground_id = ?1");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  if (!*row) return std::optional<StoredState>();
  StoredState out;
  out.step = s.col_int(0);
  const std::vector<std::uint8_t> bytes = s.col_blob(1);
  s.reset();
  Result<GaState> state = decode_snapshot(bytes);
  if (!state.ok()) return corrupt(path_, "ground_states", ground_id, "state: " + state.status().message());
  out.state = std::move(state).value();
  // Genomes and lineages from `individuals` (the snapshot holds ids only).
  auto ind = db_->prepare(
      "SELECT id, genome, parent_a, parent_b, operator, birth_tournament FROM individuals "
      "WHERE ground_id = ?1 AND individual = ?2");
  MG_RETURN_IF_ERROR(ind);
  sqlite::Stmt& is = **ind;
  for (std::size_t slot = 0; slot < out.state.population.size(); ++slot) {
    Individual& member = out.state.population[slot];
    is.bind(1, ground_id).bind(2, member.id);
    auto found = is.step();
    MG_RETURN_IF_ERROR(found);
    if (!*found) {
      is.reset();
      return corrupt(path_, "ground_states", ground_id, "state: slot " + std::to_string(slot) + " holds individual " +
                                                     std::to_string(member.id) + ", which individuals lacks");
    }
    const std::int64_t row_id = is.col_int(0);
    Result<proto::Genome> genome = proto::decode_genome(is.col_blob(1));
    if (!genome.ok()) {
      is.reset();
      return corrupt(path_, "individuals", row_id, "genome: " + genome.status().message());
    }
    member.genome = std::move(genome).value();
    member.lineage.parent_a = is.is_null(2) ? 0 : is.col_u64(2);
    member.lineage.parent_b = is.is_null(3) ? 0 : is.col_u64(3);
    const std::string op = is.col_text(4);
    bool known = false;
    for (int k = 0; k < kOperatorCount && !known; ++k) {
      if (operator_name(static_cast<Operator>(k)) == op) {
        member.lineage.op = static_cast<Operator>(k);
        known = true;
      }
    }
    member.lineage.birth_tournament = is.is_null(5) ? -1 : is.col_int(5);
    is.reset();
    if (!known) return corrupt(path_, "individuals", row_id, "operator: unknown value \"" + op + "\"");
  }
  return std::optional<StoredState>(std::move(out));
}

Result<std::int64_t> Store::count_rows(std::string_view table) const {
  const auto guard = lock();
  static constexpr std::string_view kTables[] = {"experiments", "pools", "grounds", "ground_states",
                                                 "rounds", "individuals", "evaluations", "tournaments",
                                                 "tournament_stats", "promotions", "workers", "assessments",
                                                 "assessment_placements"};
  bool known = false;
  for (std::string_view t : kTables) known = known || t == table;
  if (!known) return Status::invalid_argument("count_rows: unknown table \"" + std::string(table) + "\"");
  auto st = db_->prepare("SELECT count(*) FROM " + std::string(table));
  MG_RETURN_IF_ERROR(st);
  MG_RETURN_IF_ERROR((*st)->step());
  const std::int64_t n = (*st)->col_int(0);
  (*st)->reset();
  return n;
}

Result<std::vector<GroundSummary>> Store::summary(std::int64_t experiment) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT g.id, g.label, g.tier, g.status, coalesce(g.error, ''), g.tournaments_done, g.evaluations, "
      "(SELECT s.best FROM tournament_stats s WHERE s.ground_id = g.id ORDER BY s.tournaments DESC LIMIT 1), "
      "(SELECT s.mean FROM tournament_stats s WHERE s.ground_id = g.id ORDER BY s.tournaments DESC LIMIT 1), "
      "(SELECT count(*) FROM promotions p WHERE p.ground_id = g.id), coalesce(pp.name, '') "
      "FROM grounds g LEFT JOIN pools pp ON pp.id = g.promotion_pool_id "
      "WHERE g.experiment_id = ?1 ORDER BY g.ground_index, g.replica");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, experiment);
  std::vector<GroundSummary> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    GroundSummary g;
    g.label = s.col_text(1);
    g.tier = static_cast<int>(s.col_int(2));
    const auto status = parse_enum<GroundStage>(s.col_text(3), kGroundStage);
    if (!status) return corrupt(path_, "grounds", s.col_int(0), "status: unknown value \"" + s.col_text(3) + "\"");
    g.status = *status;
    g.error = s.col_text(4);
    g.tournaments_done = s.col_int(5);
    g.evaluations = s.col_int(6);
    if (!s.is_null(7)) g.best = s.col_double(7);
    if (!s.is_null(8)) g.mean = s.col_double(8);
    g.promoted = s.col_int(9);
    g.pool = s.col_text(10);
    out.push_back(std::move(g));
  }
  s.reset();
  return out;
}

Result<std::vector<CurvePoint>> Store::fitness_curve(std::int64_t ground_id) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT tournaments, evaluated, valid, best, mean FROM tournament_stats WHERE ground_id = ?1 "
      "ORDER BY tournaments");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id);
  std::vector<CurvePoint> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    CurvePoint p;
    p.tournaments = s.col_int(0);
    p.evaluated = static_cast<int>(s.col_int(1));
    p.valid = static_cast<int>(s.col_int(2));
    if (!s.is_null(3)) p.best = s.col_double(3);
    if (!s.is_null(4)) p.mean = s.col_double(4);
    out.push_back(p);
  }
  s.reset();
  return out;
}

Result<std::vector<WorkerRow>> Store::workers() const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT name, first_seen, last_seen, batches, evaluations FROM workers ORDER BY name");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  std::vector<WorkerRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    out.push_back({s.col_text(0), s.col_text(1), s.col_text(2), s.col_int(3), s.col_int(4)});
  }
  s.reset();
  return out;
}

Result<std::optional<BestEvaluation>> Store::best_evaluation(std::int64_t ground_id) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT individual, fitness, step FROM ground_best WHERE ground_id = ?1");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  std::optional<BestEvaluation> out;
  if (*row) out = BestEvaluation{s.col_u64(0), s.col_double(1), s.col_int(2)};
  s.reset();
  return out;
}

Result<bool> Store::has_individual(std::int64_t ground_id, std::uint64_t individual) const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT 1 FROM individuals WHERE ground_id = ?1 AND individual = ?2");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id).bind(2, individual);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  const bool found = *row;
  s.reset();
  return found;
}

Result<IndividualRef> Store::individual_by_id(std::int64_t id) const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT ground_id, individual FROM individuals WHERE id = ?1");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, id);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  if (!*row) return Status::not_found(path_ + ": no individual with id " + std::to_string(id));
  IndividualRef ref{id, s.col_int(0), s.col_u64(1)};
  s.reset();
  return ref;
}

Result<IndividualRef> Store::individual_ref(std::int64_t ground_id, std::uint64_t number) const {
  const auto guard = lock();
  auto st = db_->prepare("SELECT id FROM individuals WHERE ground_id = ?1 AND individual = ?2");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id).bind(2, number);
  auto row = s.step();
  MG_RETURN_IF_ERROR(row);
  if (!*row) {
    return Status::not_found(path_ + ": no individual " + std::to_string(number) + " in ground " +
                             std::to_string(ground_id));
  }
  IndividualRef ref{s.col_int(0), ground_id, number};
  s.reset();
  return ref;
}

// ---- reads for export and replay

// There is no index by individual (its random inserts cost the writer a
// page per evaluation): the (ground_id, step, item) key is scanned from the
// individual's birth step.
Result<std::vector<EvaluationRow>> Store::evaluations_of(std::int64_t ground_id,
                                                         std::uint64_t individual) const {
  const auto guard = lock();
  auto st = db_->prepare(
      "SELECT step, item, tournament, env_seed, valid, fitness, failure FROM evaluations "
      "WHERE ground_id = ?1 AND individual = ?2 AND step >= coalesce((SELECT born_step FROM individuals "
      "WHERE ground_id = ?1 AND individual = ?2), 0) ORDER BY step, item");
  MG_RETURN_IF_ERROR(st);
  sqlite::Stmt& s = **st;
  s.bind(1, ground_id).bind(2, individual);
  std::vector<EvaluationRow> out;
  for (;;) {
    auto row = s.step();
    MG_RETURN_IF_ERROR(row);
    if (!*row) break;
    EvaluationRow e;
    e.step = s.col_int(0);
    e.item = static_cast<int>(s.col_int(1));
    if (!s.is_null(2)) e.tournament = s.col_int(2);
    e.env_seed = s.col_u64(3);
    e.valid = s.col_int(4) != 0;
    e.fitness = s.col_double(5);
    e.failure = s.col_text(6);
    out.push_back(std::move(e));
  }
  s.reset();
  return out;
}

}  // namespace mg::coordinator
