#include "coordinator/store/schema.h"

#include <string>
#include <string_view>

namespace mg::coordinator {
namespace {

// Keep in step with docs/schema.md. Seeds, RNG keys and environment seeds
// are unsigned 64-bit values stored in INTEGER columns by bit pattern (a
// value above 2^63-1 reads back negative; add 2^64 to see it unsigned).
constexpr std::string_view kTables = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

CREATE TABLE experiments (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL,
  seed          INTEGER NOT NULL,
  description   TEXT NOT NULL,
  topology_file TEXT NOT NULL,
  topology      TEXT NOT NULL,
  topology_hash TEXT NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('running', 'finished', 'failed', 'cancelled')),
  error         TEXT,
  evaluation    TEXT NOT NULL CHECK (evaluation IN ('physics', 'stand_in')),
  created_at    TEXT NOT NULL,
  finished_at   TEXT
);

CREATE TABLE pools (
  id            INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  pool_index    INTEGER NOT NULL,
  name          TEXT NOT NULL,
  min_members   INTEGER NOT NULL,
  UNIQUE (experiment_id, name),
  UNIQUE (experiment_id, pool_index)
);

CREATE TABLE grounds (
  id                  INTEGER PRIMARY KEY,
  experiment_id       INTEGER NOT NULL REFERENCES experiments(id),
  ground_index        INTEGER NOT NULL,
  replica             INTEGER NOT NULL,
  name                TEXT NOT NULL,
  label               TEXT NOT NULL,
  tier                INTEGER NOT NULL CHECK (tier IN (1, 2)),
  task                TEXT NOT NULL,
  seed                INTEGER NOT NULL,
  population          INTEGER NOT NULL,
  tournaments         INTEGER NOT NULL,
  tournament_size     INTEGER NOT NULL,
  round_size          INTEGER NOT NULL,
  eval_seconds        REAL NOT NULL,
  vision              TEXT NOT NULL,
  source_pool_id      INTEGER REFERENCES pools(id),
  promotion_pool_id   INTEGER REFERENCES pools(id),
  promotion_best      INTEGER,
  promotion_threshold REAL,
  status              TEXT NOT NULL CHECK (status IN ('waiting', 'running', 'finished', 'failed', 'cancelled')),
  error               TEXT,
  seed_promotion_id   INTEGER REFERENCES promotions(id),
  steps               INTEGER NOT NULL DEFAULT 0,
  tournaments_done    INTEGER NOT NULL DEFAULT 0,
  evaluations         INTEGER NOT NULL DEFAULT 0,
  started_at          TEXT,
  finished_at         TEXT,
  UNIQUE (experiment_id, ground_index, replica)
);

CREATE TABLE ground_states (
  ground_id     INTEGER PRIMARY KEY REFERENCES grounds(id),
  step          INTEGER NOT NULL,
  rng_key       INTEGER NOT NULL,
  census_passes INTEGER NOT NULL,
  rounds        INTEGER NOT NULL,
  tournaments   INTEGER NOT NULL,
  next_id       INTEGER NOT NULL,
  state         BLOB NOT NULL,
  state_digest  TEXT
);

CREATE TABLE ground_best (
  ground_id  INTEGER PRIMARY KEY REFERENCES grounds(id),
  individual INTEGER NOT NULL,
  fitness    REAL NOT NULL,
  step       INTEGER NOT NULL,
  item       INTEGER NOT NULL
);

CREATE TABLE rounds (
  id           INTEGER PRIMARY KEY,
  ground_id    INTEGER NOT NULL REFERENCES grounds(id),
  step         INTEGER NOT NULL,
  kind         TEXT NOT NULL CHECK (kind IN ('census', 'round')),
  number       INTEGER NOT NULL,
  evaluations  INTEGER NOT NULL,
  best         REAL,
  mean         REAL,
  worker       TEXT,
  committed_at TEXT NOT NULL,
  UNIQUE (ground_id, step)
);

CREATE TABLE individuals (
  id               INTEGER PRIMARY KEY,
  ground_id        INTEGER NOT NULL REFERENCES grounds(id),
  individual       INTEGER NOT NULL,
  genome           BLOB NOT NULL,
  parent_a         INTEGER,
  parent_b         INTEGER,
  operator         TEXT NOT NULL,
  birth_tournament INTEGER,
  born_step        INTEGER NOT NULL,
  slot             INTEGER NOT NULL,
  UNIQUE (ground_id, individual)
);

CREATE TABLE evaluations (
  id          INTEGER PRIMARY KEY,
  ground_id   INTEGER NOT NULL REFERENCES grounds(id),
  step        INTEGER NOT NULL,
  item        INTEGER NOT NULL,
  individual  INTEGER NOT NULL,
  tournament  INTEGER,
  rank        INTEGER,
  env_seed    INTEGER NOT NULL,
  valid       INTEGER NOT NULL,
  fitness     REAL NOT NULL,
  failure     TEXT NOT NULL,
  detail      TEXT NOT NULL,
  sim_steps   INTEGER NOT NULL,
  sim_digest  TEXT NOT NULL,
  UNIQUE (ground_id, step, item)
);

CREATE TABLE tournaments (
  id          INTEGER PRIMARY KEY,
  ground_id   INTEGER NOT NULL REFERENCES grounds(id),
  tournament  INTEGER NOT NULL,
  round       INTEGER NOT NULL,
  env_seed    INTEGER NOT NULL,
  winner      INTEGER NOT NULL,
  loser       INTEGER NOT NULL,
  offspring   INTEGER NOT NULL,
  operator    TEXT NOT NULL,
  fell_back   INTEGER NOT NULL,
  UNIQUE (ground_id, tournament)
);

CREATE TABLE tournament_stats (
  ground_id   INTEGER NOT NULL REFERENCES grounds(id),
  tournaments INTEGER NOT NULL,
  evaluated   INTEGER NOT NULL,
  valid       INTEGER NOT NULL,
  best        REAL,
  mean        REAL,
  PRIMARY KEY (ground_id, tournaments)
) WITHOUT ROWID;

CREATE TABLE promotions (
  id         INTEGER PRIMARY KEY,
  pool_id    INTEGER NOT NULL REFERENCES pools(id),
  ground_id  INTEGER NOT NULL REFERENCES grounds(id),
  individual INTEGER NOT NULL,
  rank       INTEGER NOT NULL,
  fitness    REAL NOT NULL,
  UNIQUE (pool_id, ground_id, rank)
);

CREATE TABLE workers (
  name        TEXT PRIMARY KEY,
  first_seen  TEXT NOT NULL,
  last_seen   TEXT NOT NULL,
  batches     INTEGER NOT NULL,
  evaluations INTEGER NOT NULL
);

CREATE TABLE assessments (
  id            INTEGER PRIMARY KEY,
  ground_id     INTEGER NOT NULL REFERENCES grounds(id),
  individual    INTEGER NOT NULL,
  placements    INTEGER NOT NULL CHECK (placements >= 1),
  seed          INTEGER NOT NULL,
  valid         INTEGER NOT NULL,
  mean          REAL,
  sd            REAL,
  ci_low        REAL,
  ci_high       REAL,
  level         REAL NOT NULL,
  tournament_fitness REAL,
  assessed_at   TEXT NOT NULL,
  UNIQUE (ground_id, individual, placements, seed)
);

CREATE TABLE assessment_placements (
  assessment_id INTEGER NOT NULL REFERENCES assessments(id),
  placement     INTEGER NOT NULL,
  env_seed      INTEGER NOT NULL,
  valid         INTEGER NOT NULL,
  fitness       REAL NOT NULL,
  failure       TEXT NOT NULL,
  PRIMARY KEY (assessment_id, placement)
);

CREATE INDEX grounds_by_experiment ON grounds (experiment_id, status);
CREATE INDEX promotions_by_ground ON promotions (ground_id);

CREATE VIEW fitness_curve AS
SELECT g.experiment_id, e.name AS experiment, g.id AS ground_id, g.name AS ground, g.replica,
       g.label, g.tier, g.task, g.vision, s.tournaments AS tournament, s.best, s.mean, s.valid
FROM tournament_stats s
JOIN grounds g ON g.id = s.ground_id
JOIN experiments e ON e.id = g.experiment_id;

CREATE VIEW pool_members AS
SELECT p.experiment_id, p.name AS pool, pr.id AS promotion_id, pr.ground_id, g.label AS ground,
       pr.individual, pr.rank, pr.fitness, i.genome
FROM promotions pr
JOIN pools p ON p.id = pr.pool_id
JOIN grounds g ON g.id = pr.ground_id
JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual;
)sql";

}  // namespace

// The numbers that mark a file as a morphogrid database of this version
// come from schema.h, the one place they are written.
std::string schema_sql() {
  const std::string version = std::to_string(kSchemaVersion);
  return "PRAGMA application_id = " + std::to_string(kApplicationId) + ";\nPRAGMA user_version = " + version +
         ";\n" + std::string(kTables) + "INSERT INTO meta (key, value) VALUES ('schema_version', '" + version +
         "'), ('application', 'morphogrid');\n";
}

}  // namespace mg::coordinator
