#include "proto/assert.h"

#include <cstdio>
#include <cstdlib>

namespace mg::detail {

void assert_fail(const char* cond, const char* msg, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: MG_ASSERT(%s) failed: %s\n", file, line, cond, msg);
  std::abort();
}

}  // namespace mg::detail
