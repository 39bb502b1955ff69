// Small file and output helpers shared by the subcommands.
#pragma once

#include <string>

#include "proto/status.h"

namespace mg::cli {

// Reads a whole file; "-" reads standard input. Errors name the path.
Result<std::string> read_text_file(const std::string& path);

// Replaces `path` with `text` through a file beside it and a rename, so a
// process reading `path` sees the old text or the new, never half of it.
// Errors (io_error) name the file.
Status replace_text_file(const std::string& path, const std::string& text);

// The exit status for a failed Status (docs/cli.md "Exit statuses"):
// kIoError and kInternal are run-time failures (1); every other code
// (invalid argument, over budget, corruption, not found) is bad input (2).
int exit_for(const Status& s);

// Prints "morphogrid <command>: <message>" on stderr.
void print_error(const std::string& command, const std::string& message);

}  // namespace mg::cli
