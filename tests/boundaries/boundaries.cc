#include "tests/boundaries/boundaries.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

namespace mg::boundaries {

namespace {

constexpr std::string_view kPartsHeading = "## Parts";
constexpr std::string_view kLibrariesHeading = "## C libraries";
constexpr std::string_view kUnitTests = "tests/unit/";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    if (end == std::string_view::npos) {
      if (start < text.size()) lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// One table row as it was written: its line number and its cells.
struct Row {
  std::size_t line = 0;
  std::vector<std::string_view> cells;
};

std::vector<std::string_view> cells_of(std::string_view line) {
  line = trim(line);
  if (line.front() == '|') line.remove_prefix(1);
  if (!line.empty() && line.back() == '|') line.remove_suffix(1);
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const auto bar = line.find('|', start);
    cells.push_back(trim(line.substr(start, bar == std::string_view::npos ? std::string_view::npos : bar - start)));
    if (bar == std::string_view::npos) return cells;
    start = bar + 1;
  }
}

bool is_separator(const Row& row) {
  return std::all_of(row.cells.begin(), row.cells.end(), [](std::string_view c) {
    return !c.empty() && c.find_first_not_of("-: ") == std::string_view::npos;
  });
}

// The body rows of the table under `heading` (header and separator rows
// left out); empty when the section or its table is missing.
std::vector<Row> table_rows(const std::vector<std::string_view>& lines, std::string_view heading) {
  std::vector<Row> rows;
  bool in_section = false;
  bool header_seen = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = trim(lines[i]);
    if (line.starts_with("#")) {
      if (in_section && !rows.empty()) break;
      in_section = line == heading;
      continue;
    }
    if (!in_section || !line.starts_with("|")) {
      if (in_section && !rows.empty()) break;  // the table ended
      continue;
    }
    Row row{i + 1, cells_of(line)};
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    if (is_separator(row)) continue;
    rows.push_back(std::move(row));
  }
  return rows;
}

// The `code spans` of a cell, in order.
std::vector<std::string> spans_of(std::string_view cell) {
  std::vector<std::string> spans;
  std::size_t at = 0;
  for (;;) {
    const auto open = cell.find('`', at);
    if (open == std::string_view::npos) return spans;
    const auto close = cell.find('`', open + 1);
    if (close == std::string_view::npos) return spans;
    spans.emplace_back(cell.substr(open + 1, close - open - 1));
    at = close + 1;
  }
}

Status row_error(std::string_view file, const Row& row, const std::string& what) {
  return Status::invalid_argument(std::string(file) + ":" + std::to_string(row.line) + ": " + what);
}

struct RawPart {
  Part part;
  std::vector<std::string> patterns;  // as written under "may include"
  const Row* row = nullptr;
};

Result<std::vector<RawPart>> read_parts(const std::vector<Row>& rows, std::string_view file) {
  std::vector<RawPart> parts;
  std::set<std::string> names;
  for (const Row& row : rows) {
    if (row.cells.size() != 3) return row_error(file, row, "a row of \"Parts\" has 3 cells (part | files | may include)");
    const auto name = spans_of(row.cells[0]);
    if (name.size() != 1) return row_error(file, row, "the part cell names one part in `backquotes`");
    RawPart p;
    p.part.name = name[0];
    p.part.paths = spans_of(row.cells[1]);
    if (p.part.paths.empty()) return row_error(file, row, "part " + p.part.name + " has no files");
    p.patterns = spans_of(row.cells[2]);
    p.row = &row;
    if (!names.insert(p.part.name).second) return row_error(file, row, "part " + p.part.name + " is named twice");
    parts.push_back(std::move(p));
  }
  return parts;
}

// Expands a "may include" entry: a part name, "*" (every part) or
// "prefix*" (every part whose name starts with prefix).
Status expand(const std::vector<RawPart>& parts, RawPart& p, std::string_view file) {
  std::set<std::string> out;
  for (const std::string& pattern : p.patterns) {
    const bool wild = pattern.ends_with('*');
    const std::string_view stem = wild ? std::string_view(pattern).substr(0, pattern.size() - 1) : pattern;
    bool matched = false;
    for (const RawPart& q : parts) {
      if (wild ? q.part.name.starts_with(stem) : q.part.name == stem) {
        matched = true;
        if (q.part.name != p.part.name) out.insert(q.part.name);
      }
    }
    if (!matched) return row_error(file, *p.row, "part " + p.part.name + " may include `" + pattern + "`, which names no part");
  }
  p.part.may_include.assign(out.begin(), out.end());
  return Status::ok();
}

// Depth-first search for a cycle of "may include" edges; `path` holds the
// parts on the current walk.
bool find_cycle(const std::map<std::string, const Part*>& by_name, const Part& at,
                std::map<std::string, int>& state, std::vector<std::string>& path) {
  state[at.name] = 1;
  path.push_back(at.name);
  for (const std::string& next : at.may_include) {
    if (state[next] == 1) {
      path.erase(path.begin(), std::find(path.begin(), path.end(), next));
      path.push_back(next);
      return true;
    }
    if (state[next] == 0 && find_cycle(by_name, *by_name.at(next), state, path)) return true;
  }
  path.pop_back();
  state[at.name] = 2;
  return false;
}

Status check_acyclic(const Table& table, std::string_view file) {
  std::map<std::string, const Part*> by_name;
  for (const Part& p : table.parts) by_name[p.name] = &p;
  std::map<std::string, int> state;  // 0 unseen, 1 on the walk, 2 done
  for (const Part& p : table.parts) {
    std::vector<std::string> path;
    if (state[p.name] == 0 && find_cycle(by_name, p, state, path)) {
      std::string text;
      for (const std::string& name : path) text += (text.empty() ? "" : " -> ") + name;
      return Status::invalid_argument(std::string(file) + ": the parts' dependencies have a cycle: " + text);
    }
  }
  return Status::ok();
}

Result<std::vector<Library>> read_libraries(const std::vector<Row>& rows, const Table& table, std::string_view file) {
  std::vector<Library> libraries;
  for (const Row& row : rows) {
    if (row.cells.size() != 3) {
      return row_error(file, row, "a row of \"C libraries\" has 3 cells (library | headers | included only by)");
    }
    Library lib{std::string(row.cells[0]), spans_of(row.cells[1]), spans_of(row.cells[2])};
    if (lib.name.empty() || lib.headers.empty()) return row_error(file, row, "a library row needs a name and headers");
    for (const std::string& owner : lib.owners) {
      const bool known = std::any_of(table.parts.begin(), table.parts.end(), [&](const Part& p) { return p.name == owner; });
      if (!known) return row_error(file, row, lib.name + " is included by `" + owner + "`, which names no part");
    }
    libraries.push_back(std::move(lib));
  }
  return libraries;
}

// What a `#include` directive names, and whether it is written <angled>.
struct Directive {
  std::string name;
  bool angled = false;
};

// The directive on `line`; nullopt when the line is no include directive.
std::optional<Directive> include_of(std::string_view line) {
  line = trim(line);
  if (!line.starts_with('#')) return std::nullopt;
  line = trim(line.substr(1));
  if (!line.starts_with("include")) return std::nullopt;
  line = trim(line.substr(7));
  if (line.empty() || (line.front() != '<' && line.front() != '"')) return std::nullopt;
  const char close = line.front() == '<' ? '>' : '"';
  const auto end = line.find(close, 1);
  if (end == std::string_view::npos) return std::nullopt;
  return Directive{std::string(line.substr(1, end - 1)), close == '>'};
}

std::string quoted(const Directive& d) {
  return d.angled ? "#include <" + d.name + ">" : "#include \"" + d.name + "\"";
}

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text.empty() ? "no part" : text;
}

// The rule a quoted include breaks, or "" when it keeps them.
std::string quoted_rule(const Table& table, const Part& part, const Directive& d) {
  const Part* target = part_of(table, d.name);
  if (target == nullptr) return "names no part (quoted includes are written from the top of the tree)";
  if (target == &part) return "";
  const auto& allowed = part.may_include;
  if (std::find(allowed.begin(), allowed.end(), target->name) != allowed.end()) return "";
  return part.name + " may not include " + target->name;
}

// The rule an angled include breaks, or "" when it keeps them. `tested` is
// the part a unit test under tests/unit/ mirrors (nullptr otherwise).
std::string library_rule(const Table& table, const Part& part, const Part* tested, const Directive& d) {
  for (const Library& lib : table.libraries) {
    const bool is_lib = std::any_of(lib.headers.begin(), lib.headers.end(),
                                    [&](const std::string& h) { return d.name.starts_with(h); });
    if (!is_lib) continue;
    for (const std::string& owner : lib.owners) {
      if (owner == part.name || (tested != nullptr && owner == tested->name)) return "";
    }
    return lib.name + " is included only by " + join(lib.owners) + ", not by " +
           (tested != nullptr ? tested->name + "'s tests" : part.name);
  }
  return "";
}

bool is_source(const std::string& name) {
  static const std::vector<std::string> kExtensions = {".h", ".hh", ".hpp", ".hxx", ".c", ".cc", ".cpp", ".cxx", ".inc"};
  std::string_view stem = name;
  if (stem.ends_with(".in")) stem.remove_suffix(3);
  return std::any_of(kExtensions.begin(), kExtensions.end(), [&](const std::string& e) { return stem.ends_with(e); });
}

}  // namespace

Result<Table> parse_table(std::string_view markdown, std::string_view file) {
  const auto lines = lines_of(markdown);
  const auto part_rows = table_rows(lines, kPartsHeading);
  const auto library_rows = table_rows(lines, kLibrariesHeading);
  if (part_rows.empty()) return Status::invalid_argument(std::string(file) + ": no table under \"" + std::string(kPartsHeading) + "\"");
  if (library_rows.empty()) {
    return Status::invalid_argument(std::string(file) + ": no table under \"" + std::string(kLibrariesHeading) + "\"");
  }
  auto raw = read_parts(part_rows, file);
  MG_RETURN_IF_ERROR(raw);
  Table table;
  for (RawPart& p : *raw) {
    MG_RETURN_IF_ERROR(expand(*raw, p, file));
    table.parts.push_back(p.part);
  }
  MG_RETURN_IF_ERROR(check_acyclic(table, file));
  auto libraries = read_libraries(library_rows, table, file);
  MG_RETURN_IF_ERROR(libraries);
  table.libraries = std::move(libraries).value();
  return table;
}

const Part* part_of(const Table& table, std::string_view path) {
  const Part* best = nullptr;
  std::size_t best_length = 0;
  for (const Part& p : table.parts) {
    for (const std::string& prefix : p.paths) {
      if (path.starts_with(prefix) && prefix.size() > best_length) {
        best = &p;
        best_length = prefix.size();
      }
    }
  }
  return best;
}

std::vector<std::string> check_file(const Table& table, std::string_view path, std::string_view content) {
  const Part* part = part_of(table, path);
  if (part == nullptr) return {std::string(path) + ": in no part of the table (docs/boundaries.md, \"Parts\")"};
  const Part* tested = path.starts_with(kUnitTests) ? part_of(table, path.substr(kUnitTests.size())) : nullptr;
  std::vector<std::string> violations;
  const auto lines = lines_of(content);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto d = include_of(lines[i]);
    if (!d) continue;
    const std::string rule = d->angled ? library_rule(table, *part, tested, *d) : quoted_rule(table, *part, *d);
    if (rule.empty()) continue;
    violations.push_back(std::string(path) + ":" + std::to_string(i + 1) + ": " + quoted(*d) + ": " + rule +
                         " (docs/boundaries.md)");
  }
  return violations;
}

Result<TreeReport> check_tree(const Table& table, const std::string& root) {
  namespace fs = std::filesystem;
  std::set<std::string> tops;
  for (const Part& p : table.parts) {
    for (const std::string& path : p.paths) tops.insert(path.substr(0, path.find('/')));
  }
  std::vector<std::string> files;
  for (const std::string& top : tops) {
    std::error_code ec;
    if (!fs::is_directory(fs::path(root) / top, ec)) continue;
    for (fs::recursive_directory_iterator it(fs::path(root) / top, ec), end; it != end; it.increment(ec)) {
      if (ec) return Status::io_error(root + "/" + top + ": " + ec.message());
      if (it->is_regular_file() && is_source(it->path().filename().string())) {
        files.push_back(it->path().lexically_relative(root).generic_string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  TreeReport report;
  for (const std::string& file : files) {
    std::ifstream in(fs::path(root) / file, std::ios::binary);
    if (!in) return Status::io_error(root + "/" + file + ": cannot be opened");
    std::stringstream text;
    text << in.rdbuf();
    if (in.bad()) return Status::io_error(root + "/" + file + ": cannot be read");
    auto found = check_file(table, file, text.str());
    report.violations.insert(report.violations.end(), found.begin(), found.end());
    const Part* part = part_of(table, file);
    if (part != nullptr) ++report.files[part->name];
  }
  return report;
}

}  // namespace mg::boundaries
