// Small file and output helpers shared by the subcommands.
#pragma once

#include <string>

#include "proto/status.h"

namespace mg::cli {

// Reads a whole file; "-" reads standard input. Errors name the path.
Result<std::string> read_text_file(const std::string& path);

// Prints "morphogrid <command>: <message>" on stderr.
void print_error(const std::string& command, const std::string& message);

}  // namespace mg::cli
