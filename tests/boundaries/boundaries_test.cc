// The boundaries between the parts (docs/boundaries.md): the source tree
// keeps both tables, and the check names the file, line and include of
// every kind of violation, on sources given as text.
#include "tests/boundaries/boundaries.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mg::boundaries {
namespace {

const std::string kTableFile = "docs/boundaries.md";
const std::vector<const char*> kExpectedParts = {"proto", "proto/idl/messages", "proto/idl/wire", "web",
                                                 "coordinator/store", "coordinator/status", "coordinator/transport",
                                                 "worker/physics", "worker/transport", "cli", "tests", "bench"};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The project's own table, parsed once.
const Table& project_table() {
  static const Table table = [] {
    auto parsed = parse_table(read_text(std::string(MG_SOURCE_DIR) + "/" + kTableFile), kTableFile);
    EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.status().message());
    return parsed.ok() ? std::move(parsed).value() : Table{};
  }();
  return table;
}

std::vector<std::string> check(const std::string& path, const std::string& content) {
  return check_file(project_table(), path, content);
}

// A table of three parts in the layout of docs/boundaries.md: c may include
// b, b may include a, plus what is given for a and c.
std::string small_table(const std::string& c_may_include, const std::string& a_may_include = "—") {
  return "# Title\n\ntext\n\n## Parts\n\n"
         "| part | files | may include |\n"
         "| --- | --- | --- |\n"
         "| `a` | `a/` | " + a_may_include + " |\n"
         "| `b` | `b/` | `a` |\n"
         "| `c` | `c/` | `b` " + c_may_include + " |\n"
         "\n## C libraries\n\n"
         "| library | headers | included only by |\n"
         "| --- | --- | --- |\n"
         "| Lib | `lib/` | `a` |\n";
}

TEST(Boundaries, SourceTreeKeepsTheTable) {
  ASSERT_FALSE(project_table().parts.empty());
  auto report = check_tree(project_table(), MG_SOURCE_DIR);
  ASSERT_TRUE(report.ok()) << report.status().message();
  // The walk found the tree, not an empty folder.
  for (const char* name : kExpectedParts) EXPECT_GT(report->files[name], 0u) << name;
  for (const std::string& v : report->violations) ADD_FAILURE() << v;
}

TEST(Boundaries, ProjectTableHasTheExpectedParts) {
  for (const char* name : kExpectedParts) {
    EXPECT_NE(std::find_if(project_table().parts.begin(), project_table().parts.end(),
                           [&](const Part& p) { return p.name == name; }),
              project_table().parts.end())
        << name;
  }
  const Part* status = part_of(project_table(), "coordinator/status/status.h");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->name, "coordinator/status");
  // The longest path wins: the plain messages are not the DDS wire.
  EXPECT_EQ(part_of(project_table(), "proto/idl/messages.h")->name, "proto/idl/messages");
  EXPECT_EQ(part_of(project_table(), "proto/idl/batch.h")->name, "proto/idl/wire");
  EXPECT_EQ(part_of(project_table(), "proto/rng.h")->name, "proto");
  EXPECT_EQ(part_of(project_table(), "nowhere/file.h"), nullptr);
}

TEST(Boundaries, ForeignCLibraryIsNamedWithFileAndLine) {
  const auto v = check("coordinator/status/status.cc", "// status\n#include <vector>\n  #  include <sqlite3.h>\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "coordinator/status/status.cc:3: #include <sqlite3.h>: SQLite is included only by "
                  "coordinator/store, tests, not by coordinator/status (docs/boundaries.md)");
  EXPECT_TRUE(check("coordinator/store/sqlite_db.h", "#include <sqlite3.h>\n").empty());
  const auto dds = check("coordinator/scheduler/runtime.cc", "#include <dds/dds.h>\n");
  ASSERT_EQ(dds.size(), 1u);
  EXPECT_NE(dds[0].find("Cyclone DDS is included only by"), std::string::npos) << dds[0];
}

TEST(Boundaries, ForbiddenFolderIsNamedWithFileAndLine) {
  const auto v = check("coordinator/status/status_source.cc",
                       "#include \"coordinator/status/status.h\"\n"
                       "#include \"coordinator/store/store.h\"\n"
                       "#include \"coordinator/transport/dds_status_reader.h\"\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "coordinator/status/status_source.cc:3: #include \"coordinator/transport/dds_status_reader.h\": "
                  "coordinator/status may not include coordinator/transport (docs/boundaries.md)");
  // The two sides never include each other, and the DDS types stay with the transports.
  EXPECT_EQ(check("worker/eval/evaluate.cc", "#include \"coordinator/evolution/evaluator.h\"\n").size(), 1u);
  EXPECT_EQ(check("coordinator/scheduler/scheduler.cc", "#include \"proto/idl/batch.h\"\n").size(), 1u);
  EXPECT_TRUE(check("coordinator/scheduler/scheduler.cc", "#include \"proto/idl/messages.h\"\n").empty());
}

TEST(Boundaries, UnitTestMayIncludeOnlyItsOwnPartsLibrary) {
  EXPECT_TRUE(check("tests/unit/worker/physics/world_test.cc", "#include <ode/ode.h>\n").empty());
  const auto v = check("tests/unit/worker/eval/evaluate_test.cc", "#include <ode/ode.h>\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "tests/unit/worker/eval/evaluate_test.cc:1: #include <ode/ode.h>: ODE is included only by "
                  "worker/physics, not by worker/eval's tests (docs/boundaries.md)");
  EXPECT_EQ(check("tests/integration/run/run_test.cc", "#include <toml++/toml.h>\n").size(), 1u);
  // The database, the DDS topics and the dashboard's HTTP are open to every test.
  EXPECT_TRUE(check("tests/integration/run/run_test.cc",
                    "#include <sqlite3.h>\n#include <dds/dds.h>\n#include <httplib.h>\n")
                  .empty());
  EXPECT_EQ(check("bench/bench_store.cc", "#include <sqlite3.h>\n").size(), 1u);
}

TEST(Boundaries, FileOutsideEveryPartIsReported) {
  const auto v = check("coordinator/elsewhere/thing.cc", "");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "coordinator/elsewhere/thing.cc: in no part of the table (docs/boundaries.md, \"Parts\")");
  const auto relative = check("cli/main.cc", "#include \"commands.h\"\n");
  ASSERT_EQ(relative.size(), 1u);
  EXPECT_NE(relative[0].find("cli/main.cc:1: #include \"commands.h\": names no part"), std::string::npos) << relative[0];
}

TEST(Boundaries, TableWithACycleIsRefused) {
  auto ok = parse_table(small_table(""), "t.md");
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  EXPECT_EQ(ok->parts.size(), 3u);
  auto cyclic = parse_table(small_table("", "`c`"), "t.md");
  ASSERT_FALSE(cyclic.ok());
  EXPECT_EQ(cyclic.status().message(), "t.md: the parts' dependencies have a cycle: a -> c -> b -> a");
}

TEST(Boundaries, TableNamingAnUnknownPartIsRefused) {
  auto unknown = parse_table(small_table("`d`"), "t.md");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(), "t.md:11: part c may include `d`, which names no part");
  auto wildcard = parse_table(small_table("`a*`"), "t.md");
  ASSERT_TRUE(wildcard.ok()) << wildcard.status().message();
  EXPECT_EQ(wildcard->parts[2].may_include, (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(parse_table("## Parts\n\nno table\n", "t.md").ok());
}

}  // namespace
}  // namespace mg::boundaries
