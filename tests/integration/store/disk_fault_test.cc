// The database's file system fails under a running coordinator
// (docs/reliability.md, "Disk and database faults"): it fills up (a small
// tmpfs), or the kernel turns it read-only (ext4, errors=remount-ro, after
// an error). `morphogrid run` (with local workers) and `morphogrid
// coordinator` (with a worker over loopback DDS) then stop with exit 1 and
// an error naming the database file and what failed, without a crash or a
// restart by run's supervisor, their local workers gone, every commit a
// reader saw still there; once there is room (the tmpfs made bigger) or the
// file system is repaired and mounted again, the same command resumes to
// the digest of an undisturbed run.
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/runtime/child_process.h"
#include "tests/integration/store/db_query.h"
#include "tests/integration/store/scratch_fs.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr double kRunSeconds = 120.0;  // a smoke run takes seconds; only a hang reaches this
constexpr std::uint64_t kRoomy = 256ull << 20;
constexpr const char* kDomain = "186";  // this file's DDS domain (runtime tests use 151-159)

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

std::string digest_of(const std::string& db) {
  const CliResult r = run_cli({"digest", "--db", db});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_match(r.out, std::regex("[0-9a-f]{32}\n"))) << r.out;
  return r.out.substr(0, 32);
}

std::int64_t rounds(const std::string& db) { return query_int(db, "SELECT count(*) FROM rounds").value_or(0); }

// An undisturbed smoke run (in process, no DDS: the same digest): its
// digest and the size of its finished database file.
struct Reference {
  std::string digest;
  std::uint64_t bytes = 0;
};

const Reference& reference() {
  static const Reference ref = [] {
    const TestDir dir("reference");
    const std::string db = dir.file("reference.db");
    const CliResult r = run_cli({"run", smoke_path(), "--db", db, "--workers", "0", "--quiet", "--no-figures"});
    EXPECT_EQ(r.status, 0) << r.err;
    return Reference{digest_of(db), static_cast<std::uint64_t>(std::filesystem::file_size(db))};
  }();
  return ref;
}

// Processes whose environment holds `text` (the local workers of a run
// carry its discovery tag in CYCLONEDDS_URI).
std::vector<int> processes_with_environment(const std::string& text) {
  std::vector<int> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (read_file(entry.path().string() + "/environ").find(text) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

// "run: 2 local workers on loopback DDS domain 212 (mg-run-0123456789abcdef)" -> the tag.
std::string session_tag(const std::string& err) {
  std::smatch m;
  return std::regex_search(err, m, std::regex("\\((mg-run-[0-9a-f]{16})\\)")) ? m[1].str() : "";
}

// Waits for `p` to exit, noting the most rounds a reader saw committed.
int wait_noting_rounds(Child& p, const std::string& db, std::int64_t& most_seen) {
  EXPECT_TRUE(wait_for(
      [&] {
        most_seen = std::max(most_seen, rounds(db));
        return p.wait(0.0).has_value();
      },
      kRunSeconds))
      << "still running:\n" << p.err();
  return p.wait(0.0).value_or(-1);
}

// What every stop on a file system fault has: exit 1 with the database
// file named and the cause (one of `causes`), no crash and no restart, the
// local workers gone.
void expect_a_clean_stop(Child& p, int status, const std::string& db, const std::vector<std::string>& causes) {
  const std::string err = p.err();
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find(db + ": "), std::string::npos) << err;
  EXPECT_TRUE(std::any_of(causes.begin(), causes.end(),
                          [&](const std::string& c) { return err.find(c) != std::string::npos; }))
      << err;
  EXPECT_NE(err.find("run the same command to resume"), std::string::npos) << err;
  EXPECT_EQ(err.find("restarting"), std::string::npos) << err;
  EXPECT_EQ(err.find("died"), std::string::npos) << err;
  EXPECT_EQ(live_group_members(p.pid()), std::vector<pid_t>{}) << "processes of the run are left";
  if (const std::string tag = session_tag(err); !tag.empty()) {
    EXPECT_EQ(processes_with_environment(tag), std::vector<int>{}) << "local workers of " << tag << " are left";
  }
}

void expect_resumes_to_the_reference(const std::vector<std::string>& args, const std::string& dir,
                                     const std::string& db) {
  Child again(args, dir, "resumed");
  ASSERT_EQ(again.wait(kRunSeconds), std::optional<int>(0)) << again.err();
  EXPECT_NE((again.out() + again.err()).find("resuming experiment 1"), std::string::npos) << again.out();
  EXPECT_EQ(integrity_check(db), "ok");
  EXPECT_EQ(digest_of(db), reference().digest);
}

TEST(DiskFull, RunStopsNamingTheFileAndResumesOnceThereIsRoom) {
  MG_REQUIRE_SCRATCH_FS();
  const Reference& ref = reference();
  const TestDir dir;
  // Three times the finished file: the file and its write-ahead log
  // outgrow that about halfway through the run.
  const TmpfsMount fs(dir.file("small"), ref.bytes * 3);
  const std::string db = fs.path() + "/smoke.db";
  const std::vector<std::string> run = {"run", smoke_path(), "--db", db, "--no-figures"};
  std::int64_t most_seen = 0;
  {
    Child p(run, dir.path(), "full");
    const int status = wait_noting_rounds(p, db, most_seen);
    expect_a_clean_stop(p, status, db, {"database or disk is full"});
    EXPECT_NE(session_tag(p.err()), "") << "the run did not start its local workers\n" << p.err();
  }
  const std::int64_t kept = rounds(db);
  std::printf("the file system (%llu bytes) filled after %lld round commits; a reader saw %lld\n",
              static_cast<unsigned long long>(ref.bytes * 3), static_cast<long long>(kept),
              static_cast<long long>(most_seen));
  EXPECT_GT(kept, 0) << "the run failed before its first round";
  EXPECT_GE(kept, most_seen) << "a commit was lost";
  fs.resize(kRoomy);
  expect_resumes_to_the_reference(run, dir.path(), db);
}

TEST(DiskFull, CoordinatorStopsNamingTheFileAndResumesOnceThereIsRoom) {
  MG_REQUIRE_SCRATCH_FS();
  const Reference& ref = reference();
  const TestDir dir;
  const TmpfsMount fs(dir.file("small"), ref.bytes * 3);
  const std::string db = fs.path() + "/smoke.db";
  const std::vector<std::string> coordinator = {"coordinator", "--db", db, smoke_path(), "--domain", kDomain,
                                                "--min-workers", "1", "--timeout", "120"};
  Child worker({"worker", "--domain", kDomain, "--procs", "1", "--name", "w"}, dir.path(), "worker");
  std::int64_t most_seen = 0;
  {
    Child p(coordinator, dir.path(), "full");
    const int status = wait_noting_rounds(p, db, most_seen);
    expect_a_clean_stop(p, status, db, {"database or disk is full"});
  }
  EXPECT_GT(rounds(db), 0);
  EXPECT_GE(rounds(db), most_seen) << "a commit was lost";
  ASSERT_FALSE(worker.wait(0.0).has_value()) << "the worker should wait for a coordinator\n" << worker.err();
  fs.resize(kRoomy);
  expect_resumes_to_the_reference(coordinator, dir.path(), db);
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(60.0), std::optional<int>(0)) << worker.err();
}

// Starts `args` on a fresh ext4 file system, turns it read-only after 5
// round commits, expects the clean stop, repairs it and expects the same
// command to resume to the reference digest.
void turn_read_only_under(const std::vector<std::string>& args, const TestDir& dir, Ext4Mount& fs,
                          const std::string& db) {
  std::int64_t most_seen = 0;
  {
    Child p(args, dir.path(), "ro");
    ASSERT_TRUE(wait_for([&] { return rounds(db) >= 5 || p.wait(0.0).has_value(); }, kRunSeconds)) << p.err();
    ASSERT_FALSE(p.wait(0.0).has_value()) << "it ended before the fault\n" << p.err();
    most_seen = rounds(db);
    // What an operator would type is refused while the database is open
    // for writing; the kernel's own turn to read-only (on an error) is not.
    const bool remounted = fs.remount_read_only();
    std::printf("mount -o remount,ro while it writes: %s\n", remounted ? "done" : "refused (busy)");
    if (!remounted) fs.fail_to_read_only();
    ASSERT_TRUE(fs.read_only());
    const int status = p.wait(kRunSeconds).value_or(-1);
    // A write after the turn fails with EROFS; a sync of what was written
    // just before it fails with EIO.
    expect_a_clean_stop(p, status, db, {"Read-only file system (errno 30)", "Input/output error (errno 5)"});
  }
  fs.remount_after_repair();
  std::printf("a reader saw %lld round commits before the fault; the repaired file holds %lld\n",
              static_cast<long long>(most_seen), static_cast<long long>(rounds(db)));
  EXPECT_GE(rounds(db), most_seen) << "a commit was lost";
  EXPECT_LT(rounds(db), 41) << "it ended before the fault";
  expect_resumes_to_the_reference(args, dir.path(), db);
}

TEST(ReadOnlyFileSystem, RunStopsNamingTheFileAndResumesAfterTheRepair) {
  MG_REQUIRE_SCRATCH_FS();
  reference();
  const TestDir dir;
  Ext4Mount fs(dir.file("fs.img"), dir.file("ext4"), 64ull << 20);
  const std::string db = fs.path() + "/smoke.db";
  turn_read_only_under({"run", smoke_path(), "--db", db, "--no-figures"}, dir, fs, db);
}

TEST(ReadOnlyFileSystem, CoordinatorStopsNamingTheFileAndResumesAfterTheRepair) {
  MG_REQUIRE_SCRATCH_FS();
  reference();
  const TestDir dir;
  Ext4Mount fs(dir.file("fs.img"), dir.file("ext4"), 64ull << 20);
  const std::string db = fs.path() + "/smoke.db";
  Child worker({"worker", "--domain", kDomain, "--procs", "1", "--name", "w"}, dir.path(), "worker");
  turn_read_only_under({"coordinator", "--db", db, smoke_path(), "--domain", kDomain, "--min-workers", "1",
                        "--timeout", "120"},
                       dir, fs, db);
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(60.0), std::optional<int>(0)) << worker.err();
}

}  // namespace
}  // namespace mg::testing
