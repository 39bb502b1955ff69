// A fresh temporary directory for one test's files, removed with
// everything in it when the TestDir goes out of scope, unless the
// environment variable MG_KEEP_TEST_DIRS is set (to anything but empty or
// "0"): then it is kept and its path printed on standard error.
//
// The name is unique (mkdtemp): <tmp>/mg-<test name>-<tag>-XXXXXX, where
// <tmp> is $TMPDIR or /tmp. Declare it before the processes that write into
// it, so they are ended before it is removed.
//
// Errors: when the directory cannot be made, the constructor throws
// std::runtime_error naming the path (the test fails with that message).
#pragma once

#include <string>

namespace mg::testing {

class TestDir {
 public:
  explicit TestDir(const std::string& tag = "");
  ~TestDir();
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;

  const std::string& path() const { return path_; }
  // path() + "/" + name.
  std::string file(const std::string& name) const;

 private:
  std::string path_;
};

}  // namespace mg::testing
