// `morphogrid ... --json` (run_cli(), tests/support/run_cli.h) parsed: the
// JSON document it printed, or null when it did not exit 0 or printed
// something else.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/run_cli.h"

namespace mg::testing {

inline nlohmann::json run_cli_json(const std::vector<std::string>& args, double timeout_s = 120.0) {
  CliOptions options;
  options.timeout_s = timeout_s;
  const CliResult r = run_cli(args, options);
  if (r.status != 0) return nullptr;
  return nlohmann::json::parse(r.out, nullptr, false);
}

}  // namespace mg::testing
