#include "tests/integration/store/scratch_fs.h"

#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "tests/support/process.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

constexpr double kCommandSeconds = 60.0;

std::string program(const std::string& name) {
  const auto path = find_program(name);
  if (!path) throw std::runtime_error("scratch file system: no `" + name + "` program");
  return *path;
}

std::string joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

struct Ran {
  int status = -1;
  std::string output;
};

Ran run(const std::vector<std::string>& argv) {
  ProcessOptions o;
  o.argv = argv;
  Process p(std::move(o));
  if (!p.started()) return {-1, p.start_error()};
  const int status = p.finish(kCommandSeconds).status;
  return {status, p.out() + p.err()};
}

std::string run_or_throw(const std::vector<std::string>& argv, int max_ok_status = 0) {
  const Ran r = run(argv);
  if (r.status < 0 || r.status > max_ok_status) {
    throw std::runtime_error("`" + joined(argv) + "` failed (status " + std::to_string(r.status) + "): " + r.output);
  }
  return r.output;
}

// Mounts made from here on are this process's (and its children's) only,
// and end with them. Needs one thread (unshare of CLONE_NEWNS); when it
// cannot be done the mounts are made in the shared namespace, and the
// destructors still remove them.
void enter_private_mount_namespace() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::unshare(CLONE_NEWNS) == 0) (void)::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr);
  });
}

void unmount(const std::string& dir) {
  if (run({program("umount"), dir}).status != 0) run({program("umount"), "-l", dir});
  std::error_code ignored;
  std::filesystem::remove(dir, ignored);
}

std::string mount_options(const std::string& dir) {
  return run_or_throw({program("findmnt"), "-no", "OPTIONS", "--mountpoint", dir});
}

}  // namespace

std::optional<std::string> missing_scratch_fs() {
  if (::geteuid() != 0) return "mounting file systems needs root";
  for (const char* p : {"mount", "umount", "findmnt", "mkfs.ext4", "e2fsck", "losetup"}) {
    if (!find_program(p)) return std::string("no `") + p + "` program (util-linux, e2fsprogs)";
  }
  if (run({*find_program("losetup"), "-f"}).status != 0) return std::string("no free loop device (losetup -f)");
  return std::nullopt;
}

TmpfsMount::TmpfsMount(std::string dir, std::uint64_t bytes) : dir_(std::move(dir)) {
  enter_private_mount_namespace();
  std::filesystem::create_directories(dir_);
  run_or_throw({program("mount"), "-t", "tmpfs", "-o", "size=" + std::to_string(bytes) + ",mode=0755", "tmpfs", dir_});
}

TmpfsMount::~TmpfsMount() { unmount(dir_); }

void TmpfsMount::resize(std::uint64_t bytes) const {
  run_or_throw({program("mount"), "-o", "remount,size=" + std::to_string(bytes), dir_});
}

Ext4Mount::Ext4Mount(std::string image, std::string dir, std::uint64_t bytes)
    : image_(std::move(image)), dir_(std::move(dir)) {
  enter_private_mount_namespace();
  std::filesystem::create_directories(dir_);
  write_file(image_, "");
  std::filesystem::resize_file(image_, bytes);  // sparse
  run_or_throw({program("mkfs.ext4"), "-q", "-F", image_});
  mount();
}

void Ext4Mount::mount() {
  run_or_throw({program("mount"), "-o", "loop,errors=remount-ro", image_, dir_});
  const std::string source = run_or_throw({program("findmnt"), "-no", "SOURCE", "--mountpoint", dir_});
  device_ = std::filesystem::path(source.substr(0, source.find('\n'))).filename().string();
  if (device_.empty()) throw std::runtime_error("ext4 mount at " + dir_ + ": no loop device in findmnt's output");
}

Ext4Mount::~Ext4Mount() { unmount(dir_); }

bool Ext4Mount::remount_read_only() const {
  return run({program("mount"), "-o", "remount,ro", dir_}).status == 0;
}

void Ext4Mount::fail_to_read_only() const {
  write_file("/sys/fs/ext4/" + device_ + "/trigger_fs_error", "morphogrid test: the file system turns read-only\n");
}

bool Ext4Mount::read_only() const {
  const std::string options = "," + mount_options(dir_);
  return options.find(",ro,") != std::string::npos || options.find(",ro\n") != std::string::npos ||
         options.find("emergency_ro") != std::string::npos;
}

void Ext4Mount::remount_after_repair() {
  run_or_throw({program("umount"), dir_});
  // 1: errors were corrected (the error the kernel recorded), which is the point.
  run_or_throw({program("e2fsck"), "-fy", image_}, 1);
  mount();
}

}  // namespace mg::testing
