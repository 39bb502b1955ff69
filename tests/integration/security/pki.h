// A DDS Security PKI for a test, made with deploy/security/morphogrid-pki.sh
// in the test's directory: the cluster CA and one identity per role.
#pragma once

#include <string>

namespace mg::testing {

class TestPki {
 public:
  // Makes <dir>/<name>/ with a CA; fails the test when the script does.
  TestPki(const std::string& dir, const std::string& name);
  // ROLE NAME: an identity directory (made on first use).
  std::string identity(const std::string& role, const std::string& name);

 private:
  std::string root_;
};

}  // namespace mg::testing
