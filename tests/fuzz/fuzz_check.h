// What every fuzz target does when a property of the code under test does
// not hold: say which, and abort, which libFuzzer reports as a crash and
// saves the input (crash-<sha1>) for the regression test.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace mg::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz property broken: %s\n", what.c_str());
  std::abort();
}

}  // namespace mg::fuzz

// The message is built only when the property is broken (inputs run by the
// million).
#define MG_FUZZ_CHECK(holds, message)      \
  do {                                     \
    if (!(holds)) ::mg::fuzz::fail(message); \
  } while (false)
