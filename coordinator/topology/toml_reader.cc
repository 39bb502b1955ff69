#include "coordinator/topology/toml_reader.h"

#include <cmath>
#include <sstream>

namespace mg::coordinator::toml_reader {

SourcePos pos_of(const toml::source_region& region) {
  return {static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

Status error_at(std::string_view file, SourcePos pos, std::string_view path, std::string_view message) {
  std::string text(file);
  text += ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column) + ": ";
  text += path;
  text += ": ";
  text += message;
  return Status::invalid_argument(std::move(text));
}

std::string format_double(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

std::string_view type_name(toml::node_type type) {
  switch (type) {
    case toml::node_type::none: return "nothing";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
  }
  return "an unknown type";
}

std::string TableReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

Status TableReader::only_keys(std::initializer_list<std::string_view> allowed) const {
  for (auto&& [key, value] : *table_) {
    bool known = false;
    for (std::string_view a : allowed) known = known || key.str() == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return error_at(file_, pos_of(key.source()), path_of(key.str()),
                      "unknown key (allowed here: " + list + ")");
    }
  }
  return Status::ok();
}

SourcePos TableReader::pos_of_key(std::string_view key) const {
  const toml::node* n = find(key);
  return n != nullptr ? pos_of(n->source()) : pos();
}

Status TableReader::error(std::string_view key, std::string_view message) const {
  return error_at(file_, pos_of_key(key), key.empty() ? path_ : path_of(key), message);
}

Status TableReader::missing(std::string_view key) const {
  return error_at(file_, pos(), path_of(key), "required key is missing");
}

Status TableReader::read_int(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t& out,
                             bool required) const {
  const toml::node* n = find(key);
  if (n == nullptr) return required ? missing(key) : Status::ok();
  const auto* v = n->as_integer();
  if (v == nullptr) {
    return error(key, "must be an integer, got " + std::string(type_name(n->type())));
  }
  const std::int64_t x = v->get();
  if (x < lo || x > hi) {
    return error(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                          std::to_string(x));
  }
  out = x;
  return Status::ok();
}

Status TableReader::read_int(std::string_view key, int lo, int hi, int& out, bool required) const {
  std::int64_t x = out;
  MG_RETURN_IF_ERROR(read_int(key, std::int64_t{lo}, std::int64_t{hi}, x, required));
  out = static_cast<int>(x);
  return Status::ok();
}

Status TableReader::read_double(std::string_view key, double lo, double hi, double& out, bool lo_open,
                                bool required) const {
  const toml::node* n = find(key);
  if (n == nullptr) return required ? missing(key) : Status::ok();
  double x = 0.0;
  if (const auto* f = n->as_floating_point()) {
    x = f->get();
  } else if (const auto* i = n->as_integer()) {
    x = static_cast<double>(i->get());
  } else {
    return error(key, "must be a number, got " + std::string(type_name(n->type())));
  }
  const bool above = lo_open ? x > lo : x >= lo;
  if (!std::isfinite(x) || !above || x > hi) {
    return error(key, "must be in " + std::string(lo_open ? "(" : "[") + format_double(lo) + ", " +
                          format_double(hi) + "], got " + format_double(x));
  }
  out = x;
  return Status::ok();
}

Status TableReader::read_bool(std::string_view key, bool& out) const {
  const toml::node* n = find(key);
  if (n == nullptr) return Status::ok();
  const auto* v = n->as_boolean();
  if (v == nullptr) return error(key, "must be true or false, got " + std::string(type_name(n->type())));
  out = v->get();
  return Status::ok();
}

Status TableReader::read_string(std::string_view key, std::string& out, bool required) const {
  const toml::node* n = find(key);
  if (n == nullptr) return required ? missing(key) : Status::ok();
  const auto* v = n->as_string();
  if (v == nullptr) return error(key, "must be a string, got " + std::string(type_name(n->type())));
  out = v->get();
  return Status::ok();
}

Status TableReader::read_name(std::string_view key, std::string& out, bool required) const {
  std::string s = out;
  MG_RETURN_IF_ERROR(read_string(key, s, required));
  if (find(key) == nullptr) return Status::ok();
  if (s.empty() || s.size() > kMaxNameLength) {
    return error(key, "must have 1 to " + std::to_string(kMaxNameLength) + " characters, got " +
                          std::to_string(s.size()));
  }
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return error(key, "\"" + s + "\": only letters, digits, '_' and '-' are allowed");
  }
  out = std::move(s);
  return Status::ok();
}

Result<std::optional<TableReader>> TableReader::sub_table(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::optional<TableReader>();
  const toml::table* t = n->as_table();
  if (t == nullptr) return error(key, "must be a table, got " + std::string(type_name(n->type())));
  return std::optional<TableReader>(TableReader(file_, *t, path_of(key)));
}

}  // namespace mg::coordinator::toml_reader
