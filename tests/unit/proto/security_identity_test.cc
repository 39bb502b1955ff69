// check_security_dir (proto/security_identity.h): a complete identity
// directory gives its absolute path; a missing, unreadable or non-regular
// file is named with its path.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "proto/security_identity.h"
#include "tests/support/test_dir.h"

namespace mg::proto {
namespace {

void fill(const std::string& dir) {
  for (std::string_view f : kSecurityFiles) std::ofstream(dir + "/" + std::string(f)) << "x\n";
}

TEST(SecurityIdentity, ACompleteDirectoryGivesItsAbsolutePath) {
  const testing::TestDir dir;
  fill(dir.path());
  auto checked = check_security_dir(dir.path() + "/.");
  ASSERT_TRUE(checked.ok()) << checked.status().message();
  EXPECT_EQ(*checked, std::filesystem::canonical(dir.path()).string());
}

TEST(SecurityIdentity, AMissingFileIsNamedWithItsPath) {
  const testing::TestDir dir;
  fill(dir.path());
  std::filesystem::remove(dir.path() + "/permissions.p7s");
  auto checked = check_security_dir(dir.path());
  ASSERT_FALSE(checked.ok());
  EXPECT_EQ(checked.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(checked.status().message().find("permissions.p7s (" + std::filesystem::canonical(dir.path()).string() +
                                            "/permissions.p7s): No such file or directory"),
            std::string::npos)
      << checked.status().message();
}

TEST(SecurityIdentity, ADirectoryInPlaceOfAFileIsRefused) {
  const testing::TestDir dir;
  fill(dir.path());
  std::filesystem::remove(dir.path() + "/identity.pem");
  std::filesystem::create_directory(dir.path() + "/identity.pem");
  auto checked = check_security_dir(dir.path());
  ASSERT_FALSE(checked.ok());
  EXPECT_NE(checked.status().message().find("identity.pem"), std::string::npos) << checked.status().message();
}

TEST(SecurityIdentity, ANonexistentDirectoryIsNamed) {
  auto checked = check_security_dir("/nonexistent/identity");
  ASSERT_FALSE(checked.ok());
  EXPECT_NE(checked.status().message().find("/nonexistent/identity"), std::string::npos);
  EXPECT_FALSE(check_security_dir("").ok());
}

}  // namespace
}  // namespace mg::proto
