#include "tests/integration/security/pki.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "tests/support/run_cli.h"
#include "tests/support/process.h"
#include "tests/support/test_data.h"

namespace mg::testing {

namespace {

void pki_script(const std::vector<std::string>& args) {
  ProcessOptions o;
  o.argv = {source_dir() + "/deploy/security/morphogrid-pki.sh"};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  Process p(o);
  ASSERT_TRUE(p.started()) << p.start_error();
  const Process::Finished f = p.finish(60.0);
  ASSERT_EQ(f.status, 0) << p.err();
}

}  // namespace

TestPki::TestPki(const std::string& dir, const std::string& name) : root_(dir + "/" + name) {
  pki_script({"init", root_});
}

std::string TestPki::identity(const std::string& role, const std::string& name) {
  const std::string path = root_ + "/identities/" + name;
  if (!std::filesystem::exists(path + "/permissions.p7s")) pki_script({"identity", root_, role, name});
  return path;
}

}  // namespace mg::testing
