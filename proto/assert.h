// MG_ASSERT: checks for programmer errors only (broken invariants, misuse of
// an API against its REQUIRES clause). Never use it on input: bad input is a
// Status (status.h). Enabled when MG_ENABLE_ASSERTS is defined (Debug and CI
// builds); compiled out otherwise, so the condition must have no side effects.
#pragma once

namespace mg::detail {
[[noreturn]] void assert_fail(const char* cond, const char* msg, const char* file, int line);
}  // namespace mg::detail

#if defined(MG_ENABLE_ASSERTS)
#define MG_ASSERT(cond, msg)                                                   \
  do {                                                                         \
    if (!(cond)) ::mg::detail::assert_fail(#cond, (msg), __FILE__, __LINE__);  \
  } while (false)
#else
#define MG_ASSERT(cond, msg) \
  do {                       \
    (void)sizeof(cond);      \
  } while (false)
#endif
