// first_invalid_utf8: well-formed UTF-8 as RFC 3629 (and nlohmann::json's
// serializer, which throws on anything else) defines it.
#include <gtest/gtest.h>

#include <string>

#include "proto/utf8.h"

namespace mg::proto {
namespace {

TEST(Utf8, AcceptsAsciiAndEveryWellFormedLength) {
  EXPECT_EQ(first_invalid_utf8(""), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("walk#1"), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x9b"), std::nullopt);  // é € 🐛
  EXPECT_EQ(first_invalid_utf8("\xf4\x8f\xbf\xbf"), std::nullopt);  // U+10FFFF
}

TEST(Utf8, NamesTheFirstByteOfAMalformedSequence) {
  EXPECT_EQ(first_invalid_utf8("ab\x80"), 2u);                // lone continuation byte
  EXPECT_EQ(first_invalid_utf8("a\xc3"), 1u);                 // truncated
  EXPECT_EQ(first_invalid_utf8("\xc0\xaf"), 0u);              // overlong '/'
  EXPECT_EQ(first_invalid_utf8("\xe0\x80\xaf"), 0u);          // overlong, three bytes
  EXPECT_EQ(first_invalid_utf8("x\xed\xa0\x80"), 1u);         // a surrogate (U+D800)
  EXPECT_EQ(first_invalid_utf8("\xf4\x90\x80\x80"), 0u);      // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("ok\xe2\x82z"), 2u);           // bad continuation
  EXPECT_EQ(first_invalid_utf8(std::string("a\xff", 2)), 1u);
}

}  // namespace
}  // namespace mg::proto
