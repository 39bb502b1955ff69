#include "tests/integration/plot/xml_check.h"

#include <cctype>
#include <vector>

namespace mg::testing {
namespace {

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == ':' || c == '-' || c == '.';
}

// Checks an entity reference at text[i] == '&'; returns its end or npos.
std::size_t entity_end(const std::string& text, std::size_t i) {
  const std::size_t semi = text.find(';', i);
  if (semi == std::string::npos || semi - i > 10) return std::string::npos;
  const std::string name = text.substr(i + 1, semi - i - 1);
  if (name == "amp" || name == "lt" || name == "gt" || name == "quot" || name == "apos") return semi + 1;
  if (name.size() >= 2 && name[0] == '#') {
    const bool hex = name[1] == 'x';
    const std::size_t from = hex ? 2 : 1;
    if (from >= name.size()) return std::string::npos;
    for (std::size_t k = from; k < name.size(); ++k) {
      const auto c = static_cast<unsigned char>(name[k]);
      if (!(hex ? std::isxdigit(c) : std::isdigit(c))) return std::string::npos;
    }
    return semi + 1;
  }
  return std::string::npos;
}

}  // namespace

std::string xml_problem(const std::string& text) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t i = 0;
  auto fail = [&i](const std::string& what) { return what + " at byte " + std::to_string(i); };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '&') {
      const std::size_t end = entity_end(text, i);
      if (end == std::string::npos) return fail("bad entity reference");
      i = end;
      continue;
    }
    if (c != '<') {
      if (open.empty() && std::isspace(static_cast<unsigned char>(c)) == 0) return fail("text outside the root");
      ++i;
      continue;
    }
    auto skip_to = [&](const char* end_mark) {
      const std::size_t end = text.find(end_mark, i);
      if (end == std::string::npos) return false;
      i = end + std::char_traits<char>::length(end_mark);
      return true;
    };
    if (text.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) return fail("unterminated declaration");
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) return fail("unterminated comment");
      continue;
    }
    if (text.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) return fail("unterminated CDATA");
      continue;
    }
    const bool closing = i + 1 < text.size() && text[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < text.size() && name_char(text[j])) ++j;
    if (j == name_start) return fail("tag without a name");
    const std::string name = text.substr(name_start, j - name_start);
    if (closing) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j])) != 0) ++j;
      if (j >= text.size() || text[j] != '>') return fail("malformed end tag </" + name);
      if (open.empty() || open.back() != name) return fail("</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">"));
      open.pop_back();
      i = j + 1;
      continue;
    }
    // Attributes: name = "value" | 'value'.
    for (;;) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j])) != 0) ++j;
      if (j >= text.size()) return fail("unterminated tag <" + name);
      if (text[j] == '>' || text.compare(j, 2, "/>") == 0) break;
      const std::size_t attr_start = j;
      while (j < text.size() && name_char(text[j])) ++j;
      if (j == attr_start) return fail("bad attribute in <" + name);
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j])) != 0) ++j;
      if (j >= text.size() || text[j] != '=') return fail("attribute without a value in <" + name);
      ++j;
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j])) != 0) ++j;
      if (j >= text.size() || (text[j] != '"' && text[j] != '\'')) return fail("unquoted attribute in <" + name);
      const char quote = text[j];
      const std::size_t value_end = text.find(quote, j + 1);
      if (value_end == std::string::npos) return fail("unterminated attribute in <" + name);
      for (std::size_t k = j + 1; k < value_end; ++k) {
        if (text[k] == '<') return fail("'<' in an attribute of <" + name);
        if (text[k] == '&' && entity_end(text, k) == std::string::npos) return fail("bad entity in <" + name);
      }
      j = value_end + 1;
    }
    const bool empty = text[j] == '/';
    if (open.empty()) ++roots;
    if (roots > 1) return fail("a second root element <" + name + ">");
    if (!empty) open.push_back(name);
    i = j + (empty ? 2 : 1);
  }
  if (!open.empty()) return "unclosed <" + open.back() + "> at the end";
  if (roots != 1) return "no root element";
  return "";
}

}  // namespace mg::testing
