// deploy/k8s/: the manifests validate offline against the Kubernetes
// schemas (kubernetes-validate, pinned in deploy/local/tools-requirements.txt
// and installed by deploy/local/tools.sh into $MG_TOOLS_VENV), the
// validator does reject a broken manifest, and every morphogrid command
// line of the manifests names a real subcommand and real options.
#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/deploy/cli_options.h"
#include "tests/support/process.h"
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

TEST(Kubernetes, ManifestsNameOnlyRealSubcommandsAndOptions) {
  std::vector<std::string> args = {source_dir() + "/tests/integration/deploy/manifest_commands.py"};
  const auto files = manifests();
  args.insert(args.end(), files.begin(), files.end());
  const auto [status, output] = run_tool("python3", args);
  ASSERT_EQ(status, 0) << output;
  std::set<std::string> subcommands;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    if (j["args"].is_null()) continue;  // another program (waiting for DNS, a probe)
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

}  // namespace
}  // namespace mg::testing
