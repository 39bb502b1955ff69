#include "tests/integration/runtime/child_process.h"

#include <unistd.h>

#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

ProcessOptions child_options(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
                             const EnvAdditions& env) {
  ProcessOptions o;
  o.argv = {cli_path()};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  o.env = loopback_env();
  o.env.insert(o.env.end(), env.begin(), env.end());
  o.cwd = dir;
  o.stdout_path = dir + "/" + name + ".out";
  o.stderr_path = dir + "/" + name + ".err";
  return o;
}

}  // namespace

std::string loopback_config_uri() {
  // The discovery tag keeps two runs of the tests on one machine (other
  // build trees, other users) apart even where their domain ids are equal.
  return "file://" + source_dir() + "/deploy/dds/loopback.xml,<Discovery><Tag>mg-test-" + std::to_string(getpid()) +
         "</Tag></Discovery>";
}

EnvAdditions loopback_env() { return {{"CYCLONEDDS_URI", loopback_config_uri()}}; }

CliOptions loopback_cli(double timeout_s) {
  CliOptions o;
  o.env = loopback_env();
  o.timeout_s = timeout_s;
  return o;
}

Child::Child(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
             const EnvAdditions& env)
    : Process(child_options(args, dir, name, env)) {
  if (cli_path().empty()) {
    ADD_FAILURE() << "MG_CLI is not set (run the test through ctest)";
  } else if (!started()) {
    ADD_FAILURE() << name << ": " << start_error();
  }
}

std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  // A last line without its newline is still being written: left out.
  while (std::getline(in, line) && !in.eof()) {
    if (line.find(needle) != std::string::npos) out.push_back(line);
  }
  return out;
}

std::string dashboard_url(Child& child, double timeout_s) {
  std::string url;
  wait_for([&] {
    const auto lines = lines_with(child.err(), "dashboard: http://");
    if (lines.empty()) return false;
    url = lines.front().substr(lines.front().find("http://"));
    while (!url.empty() && (url.back() == '\n' || url.back() == '\r' || url.back() == ' ')) url.pop_back();
    return true;
  }, timeout_s);
  return url;
}

int port_of(const std::string& url) {
  std::smatch m;
  const std::regex re(R"(:(\d+)/?$)");
  return std::regex_search(url, m, re) ? std::stoi(m[1]) : 0;
}

}  // namespace mg::testing
