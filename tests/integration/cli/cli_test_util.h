// Runs the morphogrid binary (path in the MG_CLI environment variable, set
// by mg_add_test) as a child process and captures its output and status.
#pragma once

#include <string>

namespace mg::testing {

struct CommandResult {
  int exit_status = -1;  // -1 if the child did not exit normally
  std::string out;
  std::string err;
};

// `args` is appended to the binary's path and run by /bin/sh; `stdin_text`
// is fed on standard input.
CommandResult run_cli(const std::string& args, const std::string& stdin_text = "");

// A fresh temporary directory for the calling test.
std::string make_temp_dir();

void write_file(const std::string& path, const std::string& text);

}  // namespace mg::testing
