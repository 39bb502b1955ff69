// Typed, range-checked reads from a toml++ table, each error carrying the
// "<file>:<line>:<column>: <key.path>: <message>" form of topology.h.
// Internal to coordinator/topology: only this part includes toml++.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "coordinator/topology/topology.h"
#include "proto/status.h"

namespace mg::coordinator::toml_reader {

SourcePos pos_of(const toml::source_region& region);

// "file:line:column: path: message" as an invalid-argument Status.
Status error_at(std::string_view file, SourcePos pos, std::string_view path, std::string_view message);

std::string format_double(double v);

class TableReader {
 public:
  TableReader(std::string_view file, const toml::table& table, std::string path)
      : file_(file), table_(&table), path_(std::move(path)) {}

  const toml::table& table() const { return *table_; }
  std::string_view file() const { return file_; }
  const std::string& path() const { return path_; }
  SourcePos pos() const { return pos_of(table_->source()); }
  std::string path_of(std::string_view key) const;

  // Errors on the first key not in `allowed`, at the key's position.
  Status only_keys(std::initializer_list<std::string_view> allowed) const;

  const toml::node* find(std::string_view key) const { return table_->get(key); }
  SourcePos pos_of_key(std::string_view key) const;  // the value's, or the table's if absent

  Status error(std::string_view key, std::string_view message) const;
  Status missing(std::string_view key) const;

  // Each reads `key` when present (out unchanged otherwise); `required`
  // turns absence into an error. Integers must be TOML integers; doubles
  // accept integers too and must be finite.
  Status read_int(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t& out,
                  bool required = false) const;
  Status read_int(std::string_view key, int lo, int hi, int& out, bool required = false) const;
  // Range [lo, hi], or (lo, hi] when lo_open.
  Status read_double(std::string_view key, double lo, double hi, double& out, bool lo_open = false,
                     bool required = false) const;
  Status read_bool(std::string_view key, bool& out) const;
  Status read_string(std::string_view key, std::string& out, bool required = false) const;
  // A name: 1..kMaxNameLength characters of [A-Za-z0-9_-].
  Status read_name(std::string_view key, std::string& out, bool required = false) const;

  // A sub-table, or nullopt when absent. Error when the key holds another type.
  Result<std::optional<TableReader>> sub_table(std::string_view key) const;

 private:
  std::string_view file_;
  const toml::table* table_;
  std::string path_;
};

std::string_view type_name(toml::node_type type);

}  // namespace mg::coordinator::toml_reader
