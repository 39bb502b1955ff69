#include "tests/support/test_dir.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

bool keep_test_dirs() {
  const char* keep = std::getenv("MG_KEEP_TEST_DIRS");
  return keep != nullptr && *keep != '\0' && std::strcmp(keep, "0") != 0;
}

// Letters, digits, '-', '_' and '.' only: test names of parameterized
// tests hold '/'.
std::string file_name_part(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == '.';
    out += plain ? c : '_';
  }
  return out;
}

}  // namespace

TestDir::TestDir(const std::string& tag) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "mg-" + file_name_part(info != nullptr ? info->name() : "test");
  if (!tag.empty()) name += "-" + file_name_part(tag);
  std::string pattern = (std::filesystem::temp_directory_path() / (name + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("cannot make a test directory " + pattern + ": " + std::strerror(errno));
  }
  path_ = pattern;
}

TestDir::~TestDir() {
  if (keep_test_dirs()) {
    std::fprintf(stderr, "test directory kept: %s\n", path_.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TestDir::file(const std::string& name) const { return path_ + "/" + name; }

}  // namespace mg::testing
