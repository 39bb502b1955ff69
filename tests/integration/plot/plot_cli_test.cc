// `morphogrid plot` end to end on a miniature two-tier study
// (study_small.toml: two walking replicas, two vision settings with three
// replicas each, run once per test process with `morphogrid run`): SVG and
// PNG figures with one panel per setting, the requested PNG size, exit
// status 2 for bad input, and the database untouched by plotting. The
// figures are kept as test artifacts (fitness.svg, fitness.png,
// fitness_by_ground.svg) in $MG_ARTIFACT_DIR, else <build>/test-artifacts.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/xml_check.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

std::string artifact_dir() {
  const char* env = std::getenv("MG_ARTIFACT_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : std::string(MG_BINARY_DIR) + "/test-artifacts";
  fs::create_directories(dir);
  return dir;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

class PlotCli : public ::testing::Test {
 protected:
  // One study run per test process.
  static void SetUpTestSuite() {
    tmp_ = new TestDir("plot-study");
    dir_ = new std::string(tmp_->path());
    db_ = new std::string(*dir_ + "/study.db");
    const std::string topology = source_dir() + "/tests/integration/plot/study_small.toml";
    // In this process when `run` has --workers (0: no worker processes).
    const bool has_workers = run_cli({"run", "--help"}).out.find("--workers") != std::string::npos;
    std::vector<std::string> args = {"run", topology, "--db", *db_, "--quiet"};
    if (has_workers) args.insert(args.end(), {"--workers", "0"});
    const CliResult r = run_cli(args);
    run_status_ = r.status;
    run_err_ = new std::string(r.err + r.out);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete db_;
    delete run_err_;
    delete tmp_;
  }
  void SetUp() override { ASSERT_EQ(run_status_, 0) << "morphogrid run failed:\n" << *run_err_; }

  static TestDir* tmp_;
  static std::string* dir_;
  static std::string* db_;
  static std::string* run_err_;
  static int run_status_;
};
TestDir* PlotCli::tmp_ = nullptr;
std::string* PlotCli::dir_ = nullptr;
std::string* PlotCli::db_ = nullptr;
std::string* PlotCli::run_err_ = nullptr;
int PlotCli::run_status_ = -1;

TEST_F(PlotCli, SvgHasOnePanelPerVisionSettingAndIsWellFormed) {
  const std::string out = artifact_dir() + "/fitness.svg";
  const CliResult r = run_cli({"plot", "--db", *db_, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 panels by vision"), std::string::npos) << r.out;
  const std::string svg = read_file(out);
  EXPECT_EQ(xml_wellformedness_error(svg), "");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<g class=\"panel\""), 2);
  EXPECT_EQ(count(svg, "id=\"panel-1\""), 1);
  EXPECT_EQ(count(svg, "id=\"panel-2\""), 1);
  // Titles name the settings (as the study does) and count the runs.
  EXPECT_NE(svg.find("<title>signed distance + alpha \u00b7 3 runs</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>alpha + beta \u00b7 3 runs</title>"), std::string::npos);
  // Something is drawn in every panel (cairo paths).
  const std::size_t second = svg.find("id=\"panel-2\"");
  EXPECT_GT(count(svg.substr(0, second), "<path"), 10);
  EXPECT_GT(count(svg.substr(second), "<path"), 10);
}

TEST_F(PlotCli, ByGroundHasOnePanelPerGroundName) {
  const std::string out = artifact_dir() + "/fitness_by_ground.svg";
  const CliResult r = run_cli({"plot", "--db", *db_, "--experiment", "1", "--by", "ground", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = read_file(out);
  EXPECT_EQ(xml_wellformedness_error(svg), "");
  EXPECT_EQ(count(svg, "<g class=\"panel\""), 3);
  EXPECT_NE(svg.find("<title>walk (tier 1, walk) \u00b7 2 runs</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>dist-alpha (tier 2, light) \u00b7 3 runs</title>"), std::string::npos);
}

TEST_F(PlotCli, PngHasTheSignatureAndTheRequestedSize) {
  const std::string out = artifact_dir() + "/fitness.png";
  const CliResult r = run_cli({"plot", "--db", *db_, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("(\\d+)x(\\d+) px"))) << r.out;
  const std::string png = read_file(out);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), std::stoul(m[1].str()));
  EXPECT_EQ(be32(png, 20), std::stoul(m[2].str()));

  const std::string sized = *dir_ + "/sized.PNG";
  const CliResult s = run_cli({"plot", "--db", *db_, "--out", sized, "--width", "1200", "--height", "500"});
  ASSERT_EQ(s.status, 0) << s.err;
  const std::string png2 = read_file(sized);
  ASSERT_GT(png2.size(), 24u);
  EXPECT_EQ(png2.substr(1, 3), "PNG");
  EXPECT_EQ(be32(png2, 16), 1200u);
  EXPECT_EQ(be32(png2, 20), 500u);
}

TEST_F(PlotCli, BadInputExitsTwoNamingIt) {
  const CliResult ext = run_cli({"plot", "--db", *db_, "--out", *dir_ + "/fitness.pdf"});
  EXPECT_EQ(ext.status, 2);
  EXPECT_NE(ext.err.find(".pdf"), std::string::npos) << ext.err;
  EXPECT_FALSE(fs::exists(*dir_ + "/fitness.pdf"));
  const CliResult none = run_cli({"plot", "--db", *db_, "--out", *dir_ + "/fitness"});
  EXPECT_EQ(none.status, 2);
  const CliResult unknown = run_cli({"plot", "--db", *db_, "--experiment", "99", "--out", *dir_ + "/x.svg"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("99"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(*dir_ + "/x.svg"));
  const CliResult missing = run_cli({"plot", "--db", *dir_ + "/no-such.db", "--out", *dir_ + "/x.svg"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no-such.db"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(*dir_ + "/no-such.db"));
  write_file(*dir_ + "/not-a.db", "this is not a database\n");
  const CliResult garbage = run_cli({"plot", "--db", *dir_ + "/not-a.db", "--out", *dir_ + "/x.svg"});
  EXPECT_EQ(garbage.status, 2) << garbage.err;
  const CliResult by = run_cli({"plot", "--db", *db_, "--by", "tier", "--out", *dir_ + "/x.svg"});
  EXPECT_EQ(by.status, 2);
  const CliResult small =
      run_cli({"plot", "--db", *db_, "--width", "200", "--height", "200", "--out", *dir_ + "/x.svg"});
  EXPECT_EQ(small.status, 2);
  EXPECT_NE(small.err.find("too small"), std::string::npos) << small.err;
}

TEST_F(PlotCli, UnwritableOutputExitsOne) {
  for (const char* name : {"/no-such-dir/f.svg", "/no-such-dir/f.png"}) {
    const CliResult r = run_cli({"plot", "--db", *db_, "--out", *dir_ + name});
    EXPECT_EQ(r.status, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find("no-such-dir"), std::string::npos) << r.err;
  }
}

TEST_F(PlotCli, PlottingLeavesTheDatabaseUnchanged) {
  // The main file and the write-ahead log (the -shm index is shared memory
  // that SQLite readers may touch by design).
  const std::string wal = *db_ + "-wal";
  const std::string before = read_file(*db_);
  const std::string wal_before = fs::exists(wal) ? read_file(wal) : "";
  const auto mtime = fs::last_write_time(*db_);
  ASSERT_FALSE(before.empty());
  for (const char* out : {"/a.svg", "/a.png"}) {
    const CliResult r = run_cli({"plot", "--db", *db_, "--out", *dir_ + out});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_TRUE(read_file(*db_) == before);
  EXPECT_TRUE((fs::exists(wal) ? read_file(wal) : "") == wal_before);
  EXPECT_EQ(fs::last_write_time(*db_), mtime);
}

}  // namespace
}  // namespace mg::testing
