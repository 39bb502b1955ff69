// Damaged databases (docs/reliability.md, "Disk and database faults"): a
// file cut short (inside its first page, mid-page, at a page boundary, by
// one byte), a page overwritten in the middle of the file, a schema
// version from the future, a genome or a GA state blob of a future format.
// Every command that opens a database refuses each of them at open with
// exit 2 and an error naming the file and the damage, never a crash, and
// leaves the file as it was; `run` and `coordinator` never resume from one.
#include <signal.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/store/schema.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr double kRunSeconds = 120.0;

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

// Two databases to damage, made once per test process and kept in a
// directory of their own: `finished` (a whole smoke run) and `halfway`
// (a smoke run killed inside its 12th commit: an experiment to resume).
// Both have their write-ahead log folded back into the file.
struct Bases {
  TestDir dir{"bases"};
  std::string finished = dir.file("finished.db");
  std::string halfway = dir.file("halfway.db");
};

void make_bases(const Bases& made) {
  const CliResult r = run_cli({"run", smoke_path(), "--db", made.finished, "--workers", "0", "--quiet", "--no-figures"});
  EXPECT_EQ(r.status, 0) << r.err;
  {
    Child p({"run", smoke_path(), "--db", made.halfway, "--workers", "0", "--quiet"}, made.dir.path(), "halfway",
            {{"MG_TEST_PAUSE_IN_COMMIT", "12"}});
    EXPECT_TRUE(wait_for([&] { return p.err().find("paused inside commit") != std::string::npos; }, kRunSeconds))
        << p.err();
    p.signal_group(SIGKILL);
    p.wait(30.0);
  }
  for (const std::string* db : {&made.finished, &made.halfway}) {
    EXPECT_EQ(integrity_check(*db), "ok");
    exec_sql(*db, "PRAGMA wal_checkpoint(TRUNCATE)");
  }
  EXPECT_EQ(query_int(made.halfway, "SELECT count(*) FROM experiments WHERE status = 'running'"), 1);
}

// Made at the first use, removed when the test process exits.
const Bases& bases() {
  static const Bases b;
  static const bool made = (make_bases(b), true);
  (void)made;
  return b;
}

// Every command that opens a database, on `db`; `dir` for their outputs.
struct Command {
  std::string name;
  std::function<std::vector<std::string>(const std::string& db, const std::string& dir)> args;
  bool resumes = false;  // damaged on the halfway database (it would resume)
};

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"run", [](const std::string& db, const std::string&) {
         return std::vector<std::string>{"run", smoke_path(), "--db", db, "--workers", "0", "--quiet", "--no-figures"};
       }, true},
      {"coordinator", [](const std::string& db, const std::string&) {
         return std::vector<std::string>{"coordinator", "--db", db, "--domain", "187", "--timeout", "20"};
       }, true},
      {"status", [](const std::string& db, const std::string&) { return std::vector<std::string>{"status", "--db", db}; }},
      {"digest", [](const std::string& db, const std::string&) { return std::vector<std::string>{"digest", "--db", db}; }},
      {"report", [](const std::string& db, const std::string&) { return std::vector<std::string>{"report", "--db", db}; }},
      {"assess", [](const std::string& db, const std::string&) {
         return std::vector<std::string>{"assess", "--db", db, "--placements", "2"};
       }},
      {"replay", [](const std::string& db, const std::string& dir) {
         return std::vector<std::string>{"replay", "--db", db, "--individual", "1", "--out", dir + "/replay.svg"};
       }},
      {"plot", [](const std::string& db, const std::string& dir) {
         return std::vector<std::string>{"plot", "--db", db, "--out", dir + "/plot.svg"};
       }},
      {"export", [](const std::string& db, const std::string&) {
         return std::vector<std::string>{"export", "--db", db, "--individual", "1"};
       }},
  };
  return all;
}

using Damage = std::function<void(const std::string& db)>;

void cut_to(const std::string& db, std::uint64_t bytes) { std::filesystem::resize_file(db, bytes); }

std::uint32_t be32(const std::string& bytes, std::size_t at) {
  auto b = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])); };
  return (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
}

constexpr std::uint64_t kPage = 4096;  // SQLite's default page size (checked below)

// The pages on the file's freelist (SQLite's file format: the first
// trunk page at header offset 32; a trunk holds the next trunk, a count
// and that many leaf pages).
std::set<std::uint32_t> free_pages(const std::string& bytes) {
  std::set<std::uint32_t> out;
  for (std::uint32_t trunk = be32(bytes, 32); trunk != 0 && out.insert(trunk).second;) {
    const std::size_t at = (trunk - 1) * kPage;
    const std::uint32_t leaves = be32(bytes, at + 4);
    for (std::uint32_t i = 0; i < leaves && at + 8 + 4 * i + 4 <= bytes.size(); ++i) out.insert(be32(bytes, at + 8 + 4 * i));
    trunk = be32(bytes, at);
  }
  return out;
}

// A page in use in the middle of the file, overwritten with noise.
void overwrite_a_middle_page(const std::string& db) {
  std::string bytes = read_file(db);
  ASSERT_EQ(bytes.size() % kPage, 0u);
  ASSERT_EQ(be32(bytes, 16) >> 16, kPage) << "page size";
  const auto pages = static_cast<std::uint32_t>(bytes.size() / kPage);
  const std::set<std::uint32_t> unused = free_pages(bytes);
  std::uint32_t page = pages / 2;
  while (page < pages && unused.count(page) > 0) ++page;
  ASSERT_LT(page, pages);
  std::mt19937 noise(20240601);
  for (std::uint64_t i = 0; i < kPage; ++i) bytes[(page - 1) * kPage + i] = static_cast<char>(noise() & 0xff);
  write_file(db, bytes);
}

// The damage, then every command on a fresh damaged copy: exit 2, the
// file and every phrase of `expected` named, the file unchanged by the
// command.
void expect_every_command_refuses(const std::string& what, const Damage& damage,
                                  const std::vector<std::string>& expected) {
  const TestDir dir(what);
  for (const Command& c : commands()) {
    SCOPED_TRACE(what + ", " + c.name);
    const std::string db = dir.file(c.name + ".db");
    std::filesystem::copy_file(c.resumes ? bases().halfway : bases().finished, db);
    damage(db);
    const std::string before = read_file(db);
    Child p(c.args(db, dir.path()), dir.path(), c.name);
    const std::optional<int> status = p.wait(kRunSeconds);
    ASSERT_TRUE(status.has_value()) << "still running\n" << p.err();
    const std::string err = p.err();
    EXPECT_EQ(*status, 2) << err;
    EXPECT_NE(err.find(db + ": "), std::string::npos) << err;
    for (const std::string& e : expected) EXPECT_NE(err.find(e), std::string::npos) << "no \"" << e << "\" in:\n" << err;
    EXPECT_EQ(read_file(db), before) << "the command changed the damaged file";
  }
}

TEST(CorruptDatabase, TheUndamagedBasesAreReadByEveryReadingCommand) {
  const TestDir dir;
  for (const Command& c : commands()) {
    if (c.resumes || c.name == "assess") continue;  // they would run (tested elsewhere)
    const CliResult r = run_cli(c.args(bases().finished, dir.path()));
    EXPECT_EQ(r.status, 0) << c.name << ": " << r.err;
  }
  EXPECT_EQ(run_cli({"status", "--db", bases().halfway}).status, 0);
}

TEST(CorruptDatabase, AFileCutShortIsRefusedByEveryCommand) {
  const std::uint64_t size = std::filesystem::file_size(bases().finished);
  const std::uint64_t halfway = std::filesystem::file_size(bases().halfway);
  ASSERT_EQ(size % kPage, 0u);
  const std::vector<std::string> truncated = {"cut short (truncated)"};
  expect_every_command_refuses("in-page-1", [](const std::string& db) { cut_to(db, 1000); }, truncated);
  expect_every_command_refuses("mid-page", [](const std::string& db) {
    cut_to(db, std::filesystem::file_size(db) / 3 + 1234);
  }, truncated);
  expect_every_command_refuses("page-boundary", [](const std::string& db) {
    cut_to(db, std::filesystem::file_size(db) / kPage * 2 / 3 * kPage);
  }, truncated);
  expect_every_command_refuses("last-byte", [](const std::string& db) {
    cut_to(db, std::filesystem::file_size(db) - 1);
  }, truncated);
  (void)halfway;
}

TEST(CorruptDatabase, AnOverwrittenPageIsRefusedByEveryCommand) {
  expect_every_command_refuses("page", overwrite_a_middle_page, {"the database is damaged"});
}

TEST(CorruptDatabase, AFutureSchemaOrBlobFormatIsRefusedByEveryCommand) {
  const std::string next = std::to_string(coordinator::kSchemaVersion + 1);
  expect_every_command_refuses("schema", [&](const std::string& db) {
    exec_sql(db, "UPDATE meta SET value = '" + next + "' WHERE key = 'schema_version'; PRAGMA user_version = " + next);
  }, {"database schema version " + next + "; this build of morphogrid reads version " +
      std::to_string(coordinator::kSchemaVersion) + " (the file was written by a newer morphogrid)"});
  // Byte 4 of a genome and byte 5 of a GA state are their format versions.
  expect_every_command_refuses("genome", [](const std::string& db) {
    exec_sql(db, "UPDATE individuals SET genome = CAST(substr(genome, 1, 3) || X'02' || substr(genome, 5) AS BLOB) "
                 "WHERE id = (SELECT max(id) FROM individuals)");
  }, {"individuals row ", ": genome: ", "unsupported format version 2"});
  expect_every_command_refuses("state", [](const std::string& db) {
    exec_sql(db, "UPDATE ground_states SET state = CAST(substr(state, 1, 4) || X'02' || substr(state, 6) AS BLOB) "
                 "WHERE ground_id = (SELECT min(ground_id) FROM ground_states)");
  }, {"ground_states row ", ": state: "});
}

}  // namespace
}  // namespace mg::testing
