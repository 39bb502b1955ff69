#include "proto/security_identity.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace mg::proto {

namespace {

// An empty string when `path` is a readable regular file, else why not.
std::string unreadable(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  struct stat st {};
  const bool regular = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  close(fd);
  return regular ? std::string() : "not a regular file";
}

}  // namespace

Result<std::string> check_security_dir(std::string_view dir) {
  if (dir.empty()) return Status::invalid_argument("security directory: empty path");
  const std::string given(dir);
  std::unique_ptr<char, decltype(&std::free)> real(realpath(given.c_str(), nullptr), &std::free);
  if (!real) return Status::invalid_argument("security directory " + given + ": " + std::strerror(errno));
  const std::string base(real.get());
  for (std::string_view file : kSecurityFiles) {
    const std::string path = base + "/" + std::string(file);
    if (const std::string why = unreadable(path); !why.empty()) {
      return Status::invalid_argument("security directory " + given + ": " + std::string(file) + " (" + path +
                                      "): " + why);
    }
  }
  return base;
}

}  // namespace mg::proto
