// `morphogrid` (the MG_CLI binary) as a child process of an integration
// test, on the loopback DDS configuration: a Process (tests/support/
// process.h) in a process group of its own, working in the test's
// directory, its standard output and error in <dir>/<name>.out and .err.
// A Child destroyed while running is ended with its whole group, so a
// failing test leaves no process behind.
#pragma once

#include <string>
#include <vector>

#include "tests/support/process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {

// deploy/dds/loopback.xml as a CYCLONEDDS_URI value, with a discovery tag
// unique to this test process ("mg-test-<pid>").
std::string loopback_config_uri();
// The environment additions of every child here: CYCLONEDDS_URI.
EnvAdditions loopback_env();
// CliOptions for run_cli() on the loopback DDS configuration.
CliOptions loopback_cli(double timeout_s = 120.0);

class Child : public Process {
 public:
  // Starts MG_CLI with `args` and `env` on top of loopback_env(). Fails the
  // test (the Child is then not running) when it cannot start.
  Child(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
        const EnvAdditions& env = {});
};

// Lines of `text` containing `needle`; a last line without its newline
// (a child still writing it) is left out.
std::vector<std::string> lines_with(const std::string& text, const std::string& needle);

// The dashboard URL a `coordinator --http` or `run --http` child prints on
// standard error ("dashboard: http://HOST:PORT/"), waited for up to
// timeout_s; "" when none came.
std::string dashboard_url(Child& child, double timeout_s = 60.0);
// The port of such a URL, or 0.
int port_of(const std::string& url);

}  // namespace mg::testing
