#include "tests/support/test_data.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mg::testing {

std::string source_dir() {
  const char* dir = std::getenv("MG_SOURCE_DIR");
  return dir != nullptr && *dir != '\0' ? dir : MG_SOURCE_DIR;
}

std::string test_data_path(const std::string& name) { return source_dir() + "/tests/data/" + name; }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "\"" << from << "\" is not in the text:\n" << text;
    return text;
  }
  return text.replace(at, from.size(), to);
}

std::string fill_test_data(const std::string& name, const std::map<std::string, std::string>& values) {
  const std::string path = test_data_path(name);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << path << ": cannot read the file";
    return "";
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string out;
  std::set<std::string> used;
  std::size_t at = 0;
  for (std::size_t open = text.find("{{"); open != std::string::npos; open = text.find("{{", at)) {
    const std::size_t close = text.find("}}", open);
    if (close == std::string::npos) {
      ADD_FAILURE() << path << ": byte " << open << ": \"{{\" without \"}}\"";
      return "";
    }
    const std::string key = text.substr(open + 2, close - open - 2);
    const auto value = values.find(key);
    if (value == values.end()) {
      ADD_FAILURE() << path << ": byte " << open << ": no value for {{" << key << "}}";
      return "";
    }
    out.append(text, at, open - at);
    out += value->second;
    used.insert(key);
    at = close + 2;
  }
  out.append(text, at, std::string::npos);
  for (const auto& [key, value] : values) {
    if (used.count(key) == 0) {
      ADD_FAILURE() << path << ": a value for " << key << ", which the file has no {{" << key << "}} for";
      return "";
    }
  }
  return out;
}

}  // namespace mg::testing
