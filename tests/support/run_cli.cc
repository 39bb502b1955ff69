#include "tests/support/run_cli.h"

#include <cstdlib>

namespace mg::testing {

std::string cli_path() {
  const char* cli = std::getenv("MG_CLI");
  return cli != nullptr ? cli : "";
}

CliResult run_cli(const std::vector<std::string>& args, const CliOptions& options) {
  CliResult r;
  const std::string cli = cli_path();
  if (cli.empty()) {
    r.err = "MG_CLI is not set (run the test through ctest)";
    return r;
  }
  ProcessOptions p;
  p.argv = {cli};
  p.argv.insert(p.argv.end(), args.begin(), args.end());
  p.env = options.env;
  p.cwd = options.cwd;
  p.stdin_text = options.stdin_text;
  Process child(std::move(p));
  if (!child.started()) {
    r.err = child.start_error();
    return r;
  }
  const Process::Finished done = child.finish(options.timeout_s);
  r.status = done.status;
  r.timed_out = done.timed_out;
  r.out = child.out();
  r.err = child.err();
  return r;
}

}  // namespace mg::testing
