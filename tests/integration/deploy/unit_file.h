// A systemd unit file and its command line as systemd would run it, for
// the tests of deploy/systemd/: the [Section] Key=Value settings, the
// environment that Environment= and EnvironmentFile= make, and ExecStart=
// expanded the way systemd.service(5) ("Command lines") and
// systemd.exec(5) describe, for the subset the units use:
//
// - specifiers %i, %I (the instance) and %%; any other is an error;
// - word splitting with "double" and 'single' quotes;
// - ${NAME} anywhere in a word: the variable's value;
// - $NAME as a whole word: the value split at whitespace (no words when
//   it is empty);
// - environment files: KEY=VALUE lines, # and ; comments, values in
//   quotes unquoted; a file named with a leading '-' may be missing;
//   files override Environment=, later files earlier ones.
//
// Paths the unit names (ExecStart's program, EnvironmentFile=,
// WorkingDirectory=) are taken under a root directory, as `systemd-analyze
// --root` and a chroot see them; "" is the real root.
//
// Errors: every function returns an error message naming the file and
// the setting (or the variable) when it cannot do what systemd would, and
// leaves its output unspecified.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace mg::testing {

struct UnitFile {
  std::string path;
  // "Section.Key" -> every value, in order.
  std::map<std::string, std::vector<std::string>> settings;

  // The values of a setting; empty when it is not set.
  std::vector<std::string> all(const std::string& section_key) const;
  // The last value of a setting; "" when it is not set.
  std::string last(const std::string& section_key) const;
};

// Reads `path`. Returns "" or an error.
std::string read_unit_file(const std::string& path, UnitFile& unit);

// Reads one environment file into `env` (overriding what it holds).
std::string read_environment_file(const std::string& path, std::map<std::string, std::string>& env);

struct Command {
  std::vector<std::string> argv;  // argv[0] under the root
  std::map<std::string, std::string> env;
  std::string working_directory;  // under the root; "" when the unit sets none
};

// The unit's [Service] ExecStart= as systemd runs it, with `instance`
// for %i. Returns "" or an error.
std::string exec_start(const UnitFile& unit, const std::string& instance, const std::string& root, Command& command);

// Splits a command line into words (quotes as above, no variables).
std::string split_words(const std::string& line, std::vector<std::string>& words);

// Expands the variables of one ExecStart= word into `out` (zero or more words).
std::string expand_word(const std::string& word, const std::map<std::string, std::string>& env,
                        std::vector<std::string>& out);

}  // namespace mg::testing
