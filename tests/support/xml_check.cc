#include "tests/support/xml_check.h"

#include <cctype>
#include <set>
#include <vector>

namespace mg::testing {
namespace {

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_' || c == ':'; }
bool name_char(char c) {
  return name_start(c) || std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '.';
}
bool space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

class Checker {
 public:
  explicit Checker(const std::string& s) : s_(s) {}

  std::string run() {
    if (s_.compare(0, 5, "<?xml") == 0 && !skip_past(2, "?>")) return fail("unterminated XML declaration");
    while (i_ < s_.size() && error_.empty()) {
      if (s_[i_] == '<') {
        markup();
      } else {
        text();
      }
    }
    if (!error_.empty()) return error_;
    if (!root_seen_) return fail("no root element");
    if (!open_.empty()) return fail("unclosed element <" + open_.back() + ">");
    return "";
  }

 private:
  std::string fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at byte " + std::to_string(i_);
    return error_;
  }

  // Moves past the next `end` at or after i_ + from; false when there is none.
  bool skip_past(std::size_t from, const char* end) {
    const std::size_t at = s_.find(end, i_ + from);
    if (at == std::string::npos) return false;
    i_ = at + std::char_traits<char>::length(end);
    return true;
  }

  void markup() {
    if (s_.compare(i_, 4, "<!--") == 0) {
      if (!skip_past(4, "-->")) fail("unterminated comment");
    } else if (s_.compare(i_, 9, "<![CDATA[") == 0) {
      if (open_.empty()) fail("CDATA outside the root element");
      if (!skip_past(9, "]]>")) fail("unterminated CDATA section");
    } else if (s_.compare(i_, 5, "<?xml") == 0 && (i_ + 5 >= s_.size() || !name_char(s_[i_ + 5]))) {
      fail("an XML declaration that is not at the start");
    } else if (s_.compare(i_, 2, "<?") == 0) {
      if (!skip_past(2, "?>")) fail("unterminated processing instruction");
    } else if (s_.compare(i_, 2, "<!") == 0) {
      fail("unexpected markup declaration");
    } else if (s_.compare(i_, 2, "</") == 0) {
      end_tag();
    } else {
      start_tag();
    }
  }

  void end_tag() {
    const std::size_t start = i_;
    i_ += 2;
    std::string name;
    if (!read_name(name)) return void(fail("bad end-tag name"));
    skip_space();
    if (i_ >= s_.size() || s_[i_] != '>') return void(fail("malformed end tag </" + name));
    if (open_.empty() || open_.back() != name) {
      i_ = start;
      return void(fail("</" + name + "> closes " + (open_.empty() ? "nothing" : "<" + open_.back() + ">")));
    }
    ++i_;
    open_.pop_back();
  }

  void start_tag() {
    if (open_.empty() && root_seen_) return void(fail("a second root element"));
    root_seen_ = true;
    ++i_;
    std::string name;
    if (!read_name(name)) return void(fail("bad start-tag name"));
    std::set<std::string> attributes;
    for (;;) {
      const bool spaced = skip_space();
      if (i_ >= s_.size()) return void(fail("unterminated start tag <" + name));
      if (s_[i_] == '>') {
        ++i_;
        open_.push_back(name);
        return;
      }
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return;
      }
      if (!spaced) return void(fail("attributes of <" + name + "> must be separated by space"));
      if (!attribute(name, attributes)) return;
    }
  }

  // name = "value" | 'value', at i_.
  bool attribute(const std::string& element, std::set<std::string>& seen) {
    std::string name;
    if (!read_name(name)) return fail("bad attribute name in <" + element + ">").empty();
    if (!seen.insert(name).second) return fail("duplicate attribute " + name + " in <" + element + ">").empty();
    skip_space();
    if (i_ >= s_.size() || s_[i_] != '=') return fail("attribute " + name + " without '='").empty();
    ++i_;
    skip_space();
    if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) return fail("unquoted attribute " + name).empty();
    const char quote = s_[i_++];
    while (i_ < s_.size() && s_[i_] != quote) {
      if (s_[i_] == '<') return fail("'<' in attribute " + name).empty();
      if (s_[i_] == '&') {
        if (!entity()) return fail("bad entity in attribute " + name).empty();
      } else {
        ++i_;
      }
    }
    if (i_ >= s_.size()) return fail("unterminated attribute " + name).empty();
    ++i_;
    return true;
  }

  void text() {
    if (open_.empty() && !space(s_[i_])) return void(fail("text outside the root element"));
    if (s_[i_] != '&') {
      ++i_;
    } else if (!entity()) {
      fail("bad entity in text");
    }
  }

  bool skip_space() {
    const std::size_t start = i_;
    while (i_ < s_.size() && space(s_[i_])) ++i_;
    return i_ > start;
  }

  bool read_name(std::string& out) {
    if (i_ >= s_.size() || !name_start(s_[i_])) return false;
    const std::size_t start = i_;
    while (i_ < s_.size() && name_char(s_[i_])) ++i_;
    out = s_.substr(start, i_ - start);
    return true;
  }

  // At '&': consumes a predefined or numeric entity reference.
  bool entity() {
    const std::size_t end = s_.find(';', i_);
    if (end == std::string::npos || end - i_ > 10) return false;
    const std::string e = s_.substr(i_ + 1, end - i_ - 1);
    bool ok = e == "amp" || e == "lt" || e == "gt" || e == "quot" || e == "apos";
    if (!ok && e.size() > 1 && e[0] == '#') {
      const bool hex = e[1] == 'x';
      const std::size_t from = hex ? 2 : 1;
      ok = from < e.size();
      for (std::size_t k = from; k < e.size(); ++k) {
        const auto c = static_cast<unsigned char>(e[k]);
        ok = ok && (hex ? std::isxdigit(c) != 0 : std::isdigit(c) != 0);
      }
    }
    if (ok) i_ = end + 1;
    return ok;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  std::vector<std::string> open_;
  bool root_seen_ = false;
  std::string error_;
};

}  // namespace

std::string xml_wellformedness_error(const std::string& text) { return Checker(text).run(); }

}  // namespace mg::testing
