// Status and Result<T>: the outcome of anything that can fail on input.
//
// Errors caused by bad input (a malformed genome, topology, DDS sample or
// database row) are reported through these types, never through asserts or
// exceptions. A message names what failed and where, e.g.
//   "nodes[3].links[1].scale: must be finite, got nan".
// Programmer errors (broken invariants) use MG_ASSERT instead (assert.h).
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "proto/assert.h"

namespace mg {

class Status {
 public:
  enum class Code {
    kOk = 0,
    kInvalidArgument,  // input breaks the format or a range
    kOverBudget,       // input is well formed but exceeds a configured budget
    kCorruption,       // bytes that cannot be decoded (truncated, garbage, wrong version)
    kNotFound,
    kIoError,
    kInternal,         // a library call failed for reasons outside the input
  };

  Status() = default;  // ok
  static Status ok() { return Status(); }
  static Status invalid_argument(std::string msg) { return {Code::kInvalidArgument, std::move(msg)}; }
  static Status over_budget(std::string msg) { return {Code::kOverBudget, std::move(msg)}; }
  static Status corruption(std::string msg) { return {Code::kCorruption, std::move(msg)}; }
  static Status not_found(std::string msg) { return {Code::kNotFound, std::move(msg)}; }
  static Status io_error(std::string msg) { return {Code::kIoError, std::move(msg)}; }
  static Status internal(std::string msg) { return {Code::kInternal, std::move(msg)}; }

  bool is_ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

  // Returns a status with `context` prefixed to the message ("context: message").
  Status with_context(const std::string& context) const {
    if (is_ok()) return *this;
    return Status(code_, context + ": " + message_);
  }

  // The same code with another message (ok stays ok).
  Status with_message(std::string message) const {
    if (is_ok()) return *this;
    return Status(code_, std::move(message));
  }

  static const char* code_name(Code code);
  std::string to_string() const;

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

// Result<T>: a value or a non-ok Status.
template <typename T>
class Result {
 public:
  Result(T value) : data_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Status status) : data_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    MG_ASSERT(!std::get<Status>(data_).is_ok(), "Result built from an ok Status without a value");
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  // REQUIRES: !ok()
  const Status& status() const {
    MG_ASSERT(!ok(), "status() of a Result that holds a value");
    return std::get<Status>(data_);
  }
  // REQUIRES: ok()
  const T& value() const& { MG_ASSERT(ok(), "value() of a failed Result"); return std::get<T>(data_); }
  T& value() & { MG_ASSERT(ok(), "value() of a failed Result"); return std::get<T>(data_); }
  T&& value() && { MG_ASSERT(ok(), "value() of a failed Result"); return std::get<T>(std::move(data_)); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace mg

// Returns early from the enclosing function with the Status of a failed
// expression (Status or Result<T>). The expression's value is looked at in
// place; a Status is copied only when it is returned.
#define MG_RETURN_IF_ERROR(expr)                                  \
  do {                                                            \
    const auto& mg_status_tmp_ = (expr);                          \
    if (!::mg::detail::is_ok(mg_status_tmp_)) {                   \
      return ::mg::detail::status_of(mg_status_tmp_);             \
    }                                                             \
  } while (false)

namespace mg::detail {
inline bool is_ok(const Status& s) { return s.is_ok(); }
template <typename T>
bool is_ok(const Result<T>& r) { return r.ok(); }
inline Status status_of(const Status& s) { return s; }
template <typename T>
Status status_of(const Result<T>& r) { return r.ok() ? Status::ok() : r.status(); }
}  // namespace mg::detail
