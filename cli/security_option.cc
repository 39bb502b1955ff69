#include "cli/security_option.h"

#include <fstream>

#include "proto/security_identity.h"

namespace mg::cli {

void add_security_option(CLI::App* sub, std::string& dir) {
  sub->add_option("--security", dir,
                  "DDS Security identity directory (deploy/security/morphogrid-pki.sh; default $MORPHOGRID_SECURITY)")
      ->envname(kSecurityEnv);
}

Result<std::string> security_dir(const std::string& given) {
  if (given.empty()) return std::string();
  auto dir = proto::check_security_dir(given);
  if (!dir.ok()) return Status::invalid_argument("--security: " + dir.status().message());
  return dir;
}

namespace {

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

std::string identity_role(const std::string& dir) { return first_line(dir + "/role"); }
std::string identity_name(const std::string& dir) { return first_line(dir + "/name"); }

}  // namespace mg::cli
