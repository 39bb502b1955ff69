// TestDir: a unique directory per instance, named for the test, removed
// with its contents, kept when MG_KEEP_TEST_DIRS is set.
#include "tests/support/test_dir.h"

#include <stdlib.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

TEST(TestDir, IsUniqueNamedForTheTestAndRemovedWithItsContents) {
  std::string first;
  {
    const TestDir a("tag");
    const TestDir b("tag");
    first = a.path();
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(fs::is_directory(a.path()));
    EXPECT_NE(a.path().find("IsUniqueNamedForTheTestAndRemovedWithItsContents-tag"), std::string::npos) << a.path();
    EXPECT_EQ(a.file("x.txt"), a.path() + "/x.txt");
    fs::create_directories(a.file("sub/dir"));
    write_file(a.file("sub/dir/f"), "text");
  }
  EXPECT_FALSE(fs::exists(first));
}

TEST(TestDir, IsKeptWhenMgKeepTestDirsIsSet) {
  std::string kept;
  ASSERT_EQ(setenv("MG_KEEP_TEST_DIRS", "1", 1), 0);
  {
    const TestDir d;
    kept = d.path();
    write_file(d.file("log"), "kept");
  }
  unsetenv("MG_KEEP_TEST_DIRS");
  EXPECT_EQ(read_file(kept + "/log"), "kept");
  std::error_code ec;
  fs::remove_all(kept, ec);
  // "0" and "" mean no.
  for (const char* no : {"0", ""}) {
    ASSERT_EQ(setenv("MG_KEEP_TEST_DIRS", no, 1), 0);
    std::string removed;
    {
      const TestDir d;
      removed = d.path();
    }
    EXPECT_FALSE(fs::exists(removed)) << "MG_KEEP_TEST_DIRS=" << no;
  }
  unsetenv("MG_KEEP_TEST_DIRS");
}

}  // namespace
}  // namespace mg::testing
