#include "proto/worker_name.h"

#include <cstdio>
#include <string>

namespace mg::proto {
namespace {

bool is_control(unsigned char b) { return b < 0x20 || b == 0x7F; }

bool is_forbidden(unsigned char b) {
  return is_control(b) || b == ' ' || b == ',' || b == ';' || b == '*' || b == '?' || b == '\\';
}

// `text` with its control characters as \xNN, so a message that quotes it
// prints on one line.
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (is_control(b)) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

Status check_worker_text(std::string_view field, std::string_view what, std::string_view text,
                         std::size_t max_bytes) {
  const std::string head = std::string(field) + ": ";
  if (text.empty()) return Status::invalid_argument(head + "empty " + std::string(what));
  if (text.size() > max_bytes) {
    return Status::invalid_argument(head + std::to_string(text.size()) + " bytes, more than " +
                                    std::to_string(max_bytes) + " for a " + std::string(what));
  }
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (!is_forbidden(b)) continue;
    const std::string which = is_control(b) ? "control character " + printable(text.substr(i, 1))
                              : b == ' '    ? std::string("a space")
                                            : "'" + std::string(1, text[i]) + "'";
    return Status::invalid_argument(head + "'" + printable(text) + "': " + which + " at byte " + std::to_string(i) +
                                    " (a " + std::string(what) +
                                    " may not contain control characters, spaces or any of , ; * ? \\)");
  }
  return Status::ok();
}

}  // namespace

Status check_worker_name(std::string_view field, std::string_view name) {
  return check_worker_text(field, "worker name", name, kMaxWorkerNameBytes);
}

Status check_worker_id(std::string_view field, std::string_view id) {
  return check_worker_text(field, "worker id", id, kMaxWorkerIdBytes);
}

}  // namespace mg::proto
