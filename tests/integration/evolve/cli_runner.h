// Runs `morphogrid` (path from the MG_CLI environment variable, set by
// mg_add_test) as a child process and captures its standard output.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

namespace mg::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

inline std::string cli_path() {
  const char* p = std::getenv("MG_CLI");
  return p != nullptr ? p : "";
}

inline std::string source_dir() {
  const char* p = std::getenv("MG_SOURCE_DIR");
  return p != nullptr ? p : MG_SOURCE_DIR;
}

// `args` is appended to the executable's path as shell words; stderr is discarded.
inline CliRun run_cli(const std::string& args) {
  CliRun r;
  const std::string cmd = "'" + cli_path() + "' " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline nlohmann::json run_cli_json(const std::string& args) {
  const CliRun r = run_cli(args);
  if (r.exit_code != 0) return nullptr;
  return nlohmann::json::parse(r.out, nullptr, false);
}

}  // namespace mg::testing
