// The boundaries between the parts of the tree (docs/boundaries.md): which
// part may include which, and which parts own a C library. The two tables
// are read from docs/boundaries.md itself, and every source file is checked
// against them.
//
// Paths are relative to the top of the tree, with '/' separators
// ("coordinator/store/store.cc"). A violation is one line of text,
// "<file>:<line>: #include <name>: <rule broken>" (or "<file>: ..." for a
// file that lies in no part).
//
// Errors of parse_table(): a table missing or malformed, a row without a
// part name or files, a part named twice, a "may include" or "included
// only by" entry that names no part, a cycle of "may include" edges; each
// message names the file and line. Of check_tree(): a file that cannot be
// read (kIoError naming it).
//
// Thread rules: plain values and pure functions, apart from check_tree()
// reading the files.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "proto/status.h"

namespace mg::boundaries {

struct Part {
  std::string name;                      // "coordinator/store"
  std::vector<std::string> paths;        // path prefixes: "coordinator/store/", "proto/idl/messages.h"
  std::vector<std::string> may_include;  // part names, "*" patterns expanded
};

struct Library {
  std::string name;                  // "SQLite"
  std::vector<std::string> headers;  // include-name prefixes: "sqlite3.h", "dds/"
  std::vector<std::string> owners;   // part names
};

struct Table {
  std::vector<Part> parts;
  std::vector<Library> libraries;
};

// The "## Parts" and "## C libraries" tables of `markdown` (the text of
// docs/boundaries.md; `file` names it in messages), checked: names known,
// no cycle.
Result<Table> parse_table(std::string_view markdown, std::string_view file);

// The part that a file (or a quoted include) belongs to: the one with the
// longest path prefix matching `path`; nullptr when none does.
const Part* part_of(const Table& table, std::string_view path);

// The violations of one source file `path` with the text `content`.
std::vector<std::string> check_file(const Table& table, std::string_view path, std::string_view content);

struct TreeReport {
  std::map<std::string, std::size_t> files;  // source files checked, per part name
  std::vector<std::string> violations;       // in path order
};

// Checks every source file under the top-level folders the table names
// (those that exist under `root`).
Result<TreeReport> check_tree(const Table& table, const std::string& root);

}  // namespace mg::boundaries
