// Runs the morphogrid executable of this build ($MG_CLI, set for every
// test by mg_add_test) to its end and returns what it did.
//
// The arguments are passed as they are (no shell). Standard input is
// `stdin_text` then end of file; standard output and error are captured.
// The run is bounded by timeout_s: a child still running then is ended
// with its whole process group (process.h) and reported timed out.
//
// Errors: MG_CLI unset, or the executable cannot be started: status -1
// and the reason in `err`.
#pragma once

#include <string>
#include <vector>

#include "tests/support/process.h"

namespace mg::testing {

struct CliOptions {
  std::string stdin_text;
  EnvAdditions env;         // on top of the test's environment
  std::string cwd;          // empty: the test's working directory
  double timeout_s = 120.0;
};

struct CliResult {
  int status = -1;  // exit status, 128 + signal, or -1 (not started)
  bool timed_out = false;
  std::string out;
  std::string err;
};

CliResult run_cli(const std::vector<std::string>& args, const CliOptions& options = {});

// $MG_CLI, or "" when it is not set.
std::string cli_path();

}  // namespace mg::testing
