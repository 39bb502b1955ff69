#include "tests/integration/deploy/cli_options.h"

#include <algorithm>
#include <map>
#include <regex>
#include <sstream>

#include "tests/support/run_cli.h"

namespace mg::testing {

std::vector<std::string> subcommand_options(const std::string& subcommand) {
  static std::map<std::string, std::vector<std::string>> cache;
  if (auto it = cache.find(subcommand); it != cache.end()) return it->second;
  const CliResult help = run_cli({subcommand, "--help"});
  std::vector<std::string> options;
  // CLI11 falls back to the top-level help for a word it does not know as a
  // subcommand: the usage line must name this one.
  const std::regex usage("Usage: \\S*morphogrid " + subcommand + "( |$)");
  if (help.status == 0 && std::regex_search(help.out, usage)) {
    // Option lines: "  --db TEXT REQUIRED ..." or "  -h,--help ...".
    const std::regex option("^\\s+(?:-\\w,)?(--[a-z0-9][a-z0-9-]*)");
    std::istringstream in(help.out);
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (std::regex_search(line, m, option)) options.push_back(m[1]);
    }
  }
  return cache[subcommand] = options;
}

std::string check_command_line(const std::vector<std::string>& args, const std::string& where) {
  if (args.empty()) return where + ": no subcommand";
  const std::vector<std::string> options = subcommand_options(args.front());
  if (options.empty()) return where + ": `morphogrid " + args.front() + "` is not a subcommand of this build";
  std::string problems;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i].rfind("--", 0) != 0) continue;
    const std::string name = args[i].substr(0, args[i].find('='));
    if (std::find(options.begin(), options.end(), name) == options.end()) {
      problems += where + ": `morphogrid " + args.front() + "` has no option " + name + "\n";
    }
  }
  return problems;
}

}  // namespace mg::testing
