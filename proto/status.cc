#include "proto/status.h"

namespace mg {

const char* Status::code_name(Code code) {
  switch (code) {
    case Code::kOk: return "ok";
    case Code::kInvalidArgument: return "invalid argument";
    case Code::kOverBudget: return "over budget";
    case Code::kCorruption: return "corruption";
    case Code::kNotFound: return "not found";
    case Code::kIoError: return "I/O error";
    case Code::kInternal: return "internal error";
  }
  return "unknown";
}

std::string Status::to_string() const {
  if (is_ok()) return "ok";
  return std::string(code_name(code_)) + ": " + message_;
}

}  // namespace mg
