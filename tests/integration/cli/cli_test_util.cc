#include "tests/integration/cli/cli_test_util.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mg::testing {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string make_temp_dir() {
  char tmpl[] = "/tmp/mg-cli-test-XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (dir == nullptr) throw std::runtime_error("mkdtemp failed");
  return dir;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

CommandResult run_cli(const std::string& args, const std::string& stdin_text) {
  const char* cli = std::getenv("MG_CLI");
  if (cli == nullptr) throw std::runtime_error("MG_CLI is not set (run the test through ctest)");
  const std::string dir = make_temp_dir();
  write_file(dir + "/stdin", stdin_text);
  const std::string cmd = std::string(cli) + " " + args + " <" + dir + "/stdin >" + dir +
                          "/stdout 2>" + dir + "/stderr";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  if (raw != -1 && WIFEXITED(raw)) r.exit_status = WEXITSTATUS(raw);
  r.out = slurp(dir + "/stdout");
  r.err = slurp(dir + "/stderr");
  std::system(("rm -rf " + dir).c_str());
  return r;
}

}  // namespace mg::testing
