#include "tests/integration/deploy/install_tree.h"

#include <filesystem>

#include "tests/support/process.h"

namespace mg::testing {

std::string install_into(const std::string& root) {
  ProcessOptions o;
  o.argv = {MG_CMAKE_COMMAND, "--install", MG_BINARY_DIR, "--prefix", "/usr/local"};
  o.env = {{"DESTDIR", root}};
  Process install(o);
  if (!install.started()) return install.start_error();
  const Process::Finished f = install.finish(120.0);
  if (f.timed_out || f.status != 0) return "cmake --install failed: " + install.out() + install.err();
  if (!std::filesystem::is_regular_file(root + "/usr/local/bin/morphogrid")) return "no bin/morphogrid installed";
  return "";
}

}  // namespace mg::testing
