// deploy/k8s/: the manifests validate offline against the Kubernetes
// schemas (kubernetes-validate, pinned in deploy/local/tools-requirements.txt
// and installed by deploy/local/tools.sh into $MG_TOOLS_VENV), the
// validator does reject a broken manifest, and every morphogrid command
// line of the manifests names a real subcommand and real options, and the
// DDS ConfigMap is what `morphogrid dds-config` writes.
#include <algorithm>
#include <regex>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/deploy/cli_options.h"
#include "tests/support/process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> manifests() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(source_dir() + "/deploy/k8s")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string venv_program(const std::string& name) { return std::string(MG_TOOLS_VENV) + "/bin/" + name; }

// Runs a program of the tools venv to its end: {status, stdout + stderr}.
std::pair<int, std::string> run_tool(const std::string& name, const std::vector<std::string>& args) {
  if (!fs::exists(venv_program(name))) {
    return {-1, venv_program(name) + " is missing: run deploy/local/tools.sh (deploy/local/test.sh does)"};
  }
  ProcessOptions o;
  o.argv = {venv_program(name)};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  Process p(o);
  if (!p.started()) return {-1, p.start_error()};
  const Process::Finished f = p.finish(120.0);
  return {f.timed_out ? -1 : f.status, p.out() + p.err()};
}

std::pair<int, std::string> validate(std::vector<std::string> files) {
  files.insert(files.begin(), {"--strict", "--quiet", "--kubernetes-version", "1.34.0"});
  return run_tool("kubernetes-validate", files);
}

TEST(Kubernetes, ManifestsValidateAgainstTheSchemas) {
  const auto files = manifests();
  ASSERT_EQ(files.size(), 3u) << "dds-config.yaml, coordinator.yaml, worker.yaml";
  const auto [status, output] = validate(files);
  EXPECT_EQ(status, 0) << output;
}

TEST(Kubernetes, TheValidatorRejectsAnUnknownField) {
  const TestDir dir("broken");
  const std::string text = read_file(source_dir() + "/deploy/k8s/worker.yaml");
  write_file(dir.file("worker.yaml"), replace_once(text, "  replicas: 2", "  replica: 2"));
  const auto [status, output] = validate({dir.file("worker.yaml")});
  EXPECT_NE(status, 0) << output;
  EXPECT_NE(output.find("replica"), std::string::npos) << output;
}

// What manifest_commands.py prints about the manifests, one object each.
std::vector<nlohmann::json> manifest_contents() {
  std::vector<std::string> args = {source_dir() + "/tests/integration/deploy/manifest_commands.py"};
  const auto files = manifests();
  args.insert(args.end(), files.begin(), files.end());
  const auto [status, output] = run_tool("python3", args);
  EXPECT_EQ(status, 0) << output;
  std::vector<nlohmann::json> objects;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << line;
    if (!j.is_discarded()) objects.push_back(std::move(j));
  }
  return objects;
}

TEST(Kubernetes, ManifestsNameOnlyRealSubcommandsAndOptions) {
  std::set<std::string> subcommands;
  for (const nlohmann::json& j : manifest_contents()) {
    if (j.contains("configmap") || j["args"].is_null()) continue;  // data; another program (DNS wait, a probe)
    const auto argv = j["args"].get<std::vector<std::string>>();
    const std::string where = j["where"];
    EXPECT_EQ(check_command_line(argv, where), "");
    subcommands.insert(argv.at(0));
    // The pod's grace period outlasts the worker's drain.
    const auto drain = std::find(argv.begin(), argv.end(), "--drain-timeout");
    if (drain != argv.end() && drain + 1 != argv.end()) {
      EXPECT_GT(j["grace"].get<double>(), std::stod(*(drain + 1))) << where;
    }
  }
  EXPECT_EQ(subcommands, (std::set<std::string>{"coordinator", "worker"}));
}

TEST(Kubernetes, TheDdsConfigMapIsWhatTheCommandInItsCommentWrites) {
  const std::string text = read_file(source_dir() + "/deploy/k8s/dds-config.yaml");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("#\\s+\\$ morphogrid (dds-config[^\\n]*)")))
      << "dds-config.yaml names the command that made it";
  std::vector<std::string> args;
  std::istringstream words(m[1].str());
  for (std::string w; words >> w;) args.push_back(w);
  const CliResult made = run_cli(args);
  ASSERT_EQ(made.status, 0) << made.err;
  std::size_t maps = 0;
  for (const nlohmann::json& j : manifest_contents()) {
    if (!j.contains("configmap")) continue;
    ++maps;
    EXPECT_EQ(j["configmap"].value("dds.xml", ""), made.out) << j["where"];
  }
  EXPECT_EQ(maps, 1u);
}

}  // namespace
}  // namespace mg::testing
