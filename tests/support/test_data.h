// Files of the source tree for tests: tests/data/ (shared topologies and
// templates), reading and writing whole files.
//
// The source tree is $MG_SOURCE_DIR (set for every test by mg_add_test),
// else the MG_SOURCE_DIR this library was built with.
#pragma once

#include <map>
#include <string>

namespace mg::testing {

std::string source_dir();
// source_dir() + "/tests/data/" + name.
std::string test_data_path(const std::string& name);

// The whole file; "" when it cannot be read.
std::string read_file(const std::string& path);
// Creates or replaces `path` with `text`. Errors: throws
// std::runtime_error naming the path.
void write_file(const std::string& path, const std::string& text);

// `text` with its first `from` replaced by `to`. Errors (the calling test
// fails, and `text` is returned unchanged): `from` is not in `text`.
std::string replace_once(std::string text, const std::string& from, const std::string& to);

// tests/data/<name> with every {{key}} replaced by values.at(key).
// Errors (the calling test fails, and the result is ""): the file cannot
// be read, a placeholder has no value, or a value has no placeholder.
std::string fill_test_data(const std::string& name, const std::map<std::string, std::string>& values);

}  // namespace mg::testing
