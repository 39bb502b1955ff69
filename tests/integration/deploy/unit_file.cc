#include "tests/integration/deploy/unit_file.h"

#include <cctype>
#include <fstream>
#include <sstream>

namespace mg::testing {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool is_name_char(char c, bool first) {
  return c == '_' || std::isalpha(static_cast<unsigned char>(c)) ||
         (!first && std::isdigit(static_cast<unsigned char>(c)));
}

bool is_name(const std::string& s) {
  if (s.empty()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_name_char(s[i], i == 0)) return false;
  }
  return true;
}

// `value` without one pair of enclosing quotes.
std::string unquote(const std::string& value) {
  if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front()) {
    return value.substr(1, value.size() - 2);
  }
  return value;
}

// %i, %I and %% of `text`; an error for any other specifier.
std::string expand_specifiers(const std::string& text, const std::string& instance, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    const char s = i + 1 < text.size() ? text[i + 1] : '\0';
    if (s == 'i' || s == 'I') {
      out += instance;
    } else if (s == '%') {
      out += '%';
    } else {
      return std::string("unsupported specifier %") + s;
    }
    ++i;
  }
  return "";
}

std::string under(const std::string& root, const std::string& path) {
  return path.empty() || path.front() != '/' ? path : root + path;
}

// Environment= values in order, each one or more KEY=VALUE words.
std::string environment_settings(const UnitFile& unit, std::map<std::string, std::string>& env) {
  for (const std::string& value : unit.all("Service.Environment")) {
    std::vector<std::string> words;
    if (std::string e = split_words(value, words); !e.empty()) return unit.path + ": Environment=" + value + ": " + e;
    for (const std::string& w : words) {
      const auto eq = w.find('=');
      if (eq == std::string::npos || !is_name(w.substr(0, eq))) {
        return unit.path + ": Environment=" + value + ": not NAME=VALUE: " + w;
      }
      env[w.substr(0, eq)] = w.substr(eq + 1);
    }
  }
  return "";
}

std::string environment_files(const UnitFile& unit, const std::string& root, std::map<std::string, std::string>& env) {
  for (std::string file : unit.all("Service.EnvironmentFile")) {
    const bool optional = !file.empty() && file.front() == '-';
    if (optional) file.erase(0, 1);
    const std::string path = under(root, file);
    if (optional && !std::ifstream(path)) continue;
    if (std::string e = read_environment_file(path, env); !e.empty()) return unit.path + ": EnvironmentFile=: " + e;
  }
  return "";
}

}  // namespace

std::vector<std::string> UnitFile::all(const std::string& section_key) const {
  const auto it = settings.find(section_key);
  return it == settings.end() ? std::vector<std::string>{} : it->second;
}

std::string UnitFile::last(const std::string& section_key) const {
  const auto values = all(section_key);
  return values.empty() ? "" : values.back();
}

std::string read_unit_file(const std::string& path, UnitFile& unit) {
  std::ifstream in(path);
  if (!in) return path + ": cannot be read";
  unit = UnitFile{path, {}};
  std::string section, line, pending;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (pending.empty() && (line.empty() || line.front() == '#' || line.front() == ';')) continue;
    if (!line.empty() && line.back() == '\\') {  // continued on the next line, joined by a space
      pending += line.substr(0, line.size() - 1) + " ";
      continue;
    }
    line = pending + line;
    pending.clear();
    if (line.front() == '[') {
      if (line.back() != ']') return path + ":" + std::to_string(number) + ": malformed section header";
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || section.empty()) {
      return path + ":" + std::to_string(number) + ": not Key=Value in a section: " + line;
    }
    unit.settings[section + "." + trim(line.substr(0, eq))].push_back(trim(line.substr(eq + 1)));
  }
  return pending.empty() ? "" : path + ": ends in a continued line";
}

std::string read_environment_file(const std::string& path, std::map<std::string, std::string>& env) {
  std::ifstream in(path);
  if (!in) return path + ": cannot be read";
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty() || line.front() == '#' || line.front() == ';') continue;
    const auto eq = line.find('=');
    const std::string key = eq == std::string::npos ? "" : trim(line.substr(0, eq));
    if (!is_name(key)) return path + ":" + std::to_string(number) + ": not NAME=VALUE: " + line;
    env[key] = unquote(trim(line.substr(eq + 1)));
  }
  return "";
}

std::string split_words(const std::string& line, std::vector<std::string>& words) {
  words.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i == line.size()) break;
    std::string word;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) {
      const char c = line[i++];
      if (c == '"' || c == '\'') {
        const auto close = line.find(c, i);
        if (close == std::string::npos) return "unterminated quote in: " + line;
        word += line.substr(i, close - i);
        i = close + 1;
      } else if (c == '\\' && i < line.size()) {
        word += line[i++];
      } else {
        word += c;
      }
    }
    words.push_back(word);
  }
  return "";
}

std::string expand_word(const std::string& word, const std::map<std::string, std::string>& env,
                        std::vector<std::string>& out) {
  if (word.size() > 1 && word.front() == '$' && is_name(word.substr(1))) {
    const auto it = env.find(word.substr(1));
    if (it == env.end()) return "variable " + word.substr(1) + " is not set";
    std::istringstream split(it->second);
    for (std::string p; split >> p;) out.push_back(p);
    return "";
  }
  std::string expanded;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (word.compare(i, 2, "${") != 0) {
      if (word[i] == '$') return "a $ that is neither ${NAME} nor a whole-word $NAME in: " + word;
      expanded += word[i];
      continue;
    }
    const auto close = word.find('}', i);
    const std::string name = close == std::string::npos ? "" : word.substr(i + 2, close - i - 2);
    if (!is_name(name)) return "malformed ${...} in: " + word;
    const auto it = env.find(name);
    if (it == env.end()) return "variable " + name + " is not set";
    expanded += it->second;
    i = close;
  }
  out.push_back(expanded);
  return "";
}

std::string exec_start(const UnitFile& unit, const std::string& instance, const std::string& root, Command& command) {
  command = Command{};
  const std::vector<std::string> lines = unit.all("Service.ExecStart");
  if (lines.size() != 1) return unit.path + ": expected one ExecStart=, found " + std::to_string(lines.size());
  std::string line;
  if (std::string e = expand_specifiers(lines.front(), instance, line); !e.empty()) {
    return unit.path + ": ExecStart=: " + e;
  }
  if (line.empty() || line.front() != '/') return unit.path + ": ExecStart= must start with an absolute path: " + line;
  if (std::string e = environment_settings(unit, command.env); !e.empty()) return e;
  if (std::string e = environment_files(unit, root, command.env); !e.empty()) return e;
  std::vector<std::string> words;
  if (std::string e = split_words(line, words); !e.empty()) return unit.path + ": ExecStart=: " + e;
  for (const std::string& w : words) {
    if (std::string e = expand_word(w, command.env, command.argv); !e.empty()) return unit.path + ": ExecStart=: " + e;
  }
  command.argv.front() = under(root, command.argv.front());
  std::string wd;
  if (std::string e = expand_specifiers(unit.last("Service.WorkingDirectory"), instance, wd); !e.empty()) {
    return unit.path + ": WorkingDirectory=: " + e;
  }
  command.working_directory = under(root, wd);
  return "";
}

}  // namespace mg::testing
