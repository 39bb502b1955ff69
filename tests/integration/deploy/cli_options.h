// Whether a morphogrid command line that a deployment file writes names
// a real subcommand and only options that subcommand has, checked against
// `morphogrid SUBCOMMAND --help` of this build ($MG_CLI).
#pragma once

#include <string>
#include <vector>

namespace mg::testing {

// The long options (--name) that `morphogrid <subcommand> --help` lists;
// empty when the subcommand does not exist.
std::vector<std::string> subcommand_options(const std::string& subcommand);

// `args` is a command line without the program: subcommand first. Returns
// "" when the subcommand exists and every word starting with "--" (before
// any '=') is one of its options; else what is wrong, naming `where`.
std::string check_command_line(const std::vector<std::string>& args, const std::string& where);

}  // namespace mg::testing
