#include "tests/integration/replay/xml_check.h"

#include <cctype>
#include <set>
#include <vector>

namespace mg::testing {
namespace {

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; }
bool name_char(char c) {
  return name_start(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
}

class Checker {
 public:
  explicit Checker(const std::string& s) : s_(s) {}

  std::string run() {
    if (s_.compare(0, 5, "<?xml") == 0) {
      const std::size_t end = s_.find("?>");
      if (end == std::string::npos) return fail("unterminated XML declaration");
      i_ = end + 2;
    }
    bool root_seen = false;
    while (i_ < s_.size()) {
      if (s_[i_] == '<') {
        if (s_.compare(i_, 4, "<!--") == 0) {
          const std::size_t end = s_.find("-->", i_ + 4);
          if (end == std::string::npos) return fail("unterminated comment");
          i_ = end + 3;
        } else if (s_.compare(i_, 2, "</") == 0) {
          i_ += 2;
          std::string name;
          if (!read_name(name)) return fail("bad end-tag name");
          skip_space();
          if (i_ >= s_.size() || s_[i_] != '>') return fail("bad end tag");
          ++i_;
          if (stack_.empty() || stack_.back() != name) return fail("end tag </" + name + "> does not match");
          stack_.pop_back();
        } else if (s_.compare(i_, 2, "<?") == 0 || s_.compare(i_, 2, "<!") == 0) {
          return fail("unexpected markup declaration");
        } else {
          if (stack_.empty() && root_seen) return fail("a second root element");
          root_seen = true;
          ++i_;
          std::string name;
          if (!read_name(name)) return fail("bad start-tag name");
          std::set<std::string> attrs;
          for (;;) {
            const bool spaced = skip_space();
            if (i_ >= s_.size()) return fail("unterminated start tag");
            if (s_[i_] == '>') {
              ++i_;
              stack_.push_back(name);
              break;
            }
            if (s_.compare(i_, 2, "/>") == 0) {
              i_ += 2;
              break;
            }
            if (!spaced) return fail("attributes must be separated by space");
            std::string attr;
            if (!read_name(attr)) return fail("bad attribute name");
            if (!attrs.insert(attr).second) return fail("duplicate attribute " + attr);
            skip_space();
            if (i_ >= s_.size() || s_[i_] != '=') return fail("attribute without '='");
            ++i_;
            skip_space();
            if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) return fail("unquoted attribute value");
            const char quote = s_[i_++];
            while (i_ < s_.size() && s_[i_] != quote) {
              if (s_[i_] == '<') return fail("'<' in an attribute value");
              if (s_[i_] == '&' && !entity()) return fail("bad entity in an attribute value");
              if (s_[i_] != '&') ++i_;
            }
            if (i_ >= s_.size()) return fail("unterminated attribute value");
            ++i_;
          }
        }
      } else {
        if (stack_.empty() && !std::isspace(static_cast<unsigned char>(s_[i_]))) {
          return fail("text outside the root element");
        }
        if (s_[i_] == '&') {
          if (!entity()) return fail("bad entity in text");
        } else {
          ++i_;
        }
      }
    }
    if (!root_seen) return fail("no root element");
    if (!stack_.empty()) return fail("unclosed element <" + stack_.back() + ">");
    return {};
  }

 private:
  std::string fail(const std::string& what) const { return what + " at byte " + std::to_string(i_); }

  bool skip_space() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }

  bool read_name(std::string& out) {
    if (i_ >= s_.size() || !name_start(s_[i_])) return false;
    const std::size_t start = i_;
    while (i_ < s_.size() && name_char(s_[i_])) ++i_;
    out = s_.substr(start, i_ - start);
    return true;
  }

  // At '&': consumes a predefined or numeric entity.
  bool entity() {
    const std::size_t end = s_.find(';', i_);
    if (end == std::string::npos || end - i_ > 10) return false;
    const std::string e = s_.substr(i_ + 1, end - i_ - 1);
    bool ok = e == "amp" || e == "lt" || e == "gt" || e == "quot" || e == "apos";
    if (!ok && e.size() > 1 && e[0] == '#') {
      ok = true;
      const bool hex = e[1] == 'x';
      for (std::size_t k = hex ? 2 : 1; k < e.size(); ++k) {
        ok = ok && (hex ? std::isxdigit(static_cast<unsigned char>(e[k])) : std::isdigit(static_cast<unsigned char>(e[k])));
      }
    }
    if (ok) i_ = end + 1;
    return ok;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  std::vector<std::string> stack_;
};

}  // namespace

std::string xml_wellformedness_error(const std::string& text) { return Checker(text).run(); }

}  // namespace mg::testing
