// Small file systems that a test makes for a database and always removes:
// a tmpfs of a given size (that fills up, and can be made bigger while
// files on it are open), and an ext4 image on a loop device mounted with
// errors=remount-ro (that the kernel turns read-only under a running
// program, as it does after an I/O error).
//
// Needs root, mount(8), and for ext4 mkfs.ext4, e2fsck and a free loop
// device; missing_scratch_fs() says what is missing and
// MG_REQUIRE_SCRATCH_FS() skips a test without them (or fails it when
// MG_REQUIRE_NETNS=1, as in CI, which runs as root).
//
// Cleaning up: the first mount moves the test process into a mount
// namespace of its own (private propagation), so its mounts are seen by
// it and its children only and vanish with them even when the test
// process is killed; the destructors unmount (lazily if busy) on every
// path, a failing test included. Declare a mount after the TestDir that
// holds it and before the processes that use it.
//
// Errors: a command that fails throws std::runtime_error naming it and its
// output (the test fails with that message; what was made is removed).
//
// Thread rules: one thread uses a mount; the first mount must be made
// while the test process has one thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tests/support/netns.h"

namespace mg::testing {

// Why these file systems cannot be made here; nullopt when they can.
std::optional<std::string> missing_scratch_fs();

#define MG_REQUIRE_SCRATCH_FS()                                                                  \
  do {                                                                                           \
    if (const auto mg_missing = ::mg::testing::missing_scratch_fs()) {                           \
      if (::mg::testing::netns_required()) FAIL() << *mg_missing << " (MG_REQUIRE_NETNS=1)";   \
      GTEST_SKIP() << *mg_missing << " (set MG_REQUIRE_NETNS=1 to fail instead)";              \
    }                                                                                            \
  } while (0)

// A tmpfs of `bytes` (rounded up to pages) at `dir`, which is created.
class TmpfsMount {
 public:
  TmpfsMount(std::string dir, std::uint64_t bytes);
  ~TmpfsMount();
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;

  const std::string& path() const { return dir_; }
  // A new size, files open or not (mount -o remount,size=).
  void resize(std::uint64_t bytes) const;

 private:
  std::string dir_;
};

// A fresh ext4 file system of `bytes` in the file `image` (outside `dir`),
// mounted at `dir` (created) through a loop device, errors=remount-ro.
class Ext4Mount {
 public:
  Ext4Mount(std::string image, std::string dir, std::uint64_t bytes);
  ~Ext4Mount();
  Ext4Mount(const Ext4Mount&) = delete;
  Ext4Mount& operator=(const Ext4Mount&) = delete;

  const std::string& path() const { return dir_; }
  // `mount -o remount,ro`: true when the kernel did it. Linux refuses it
  // (EBUSY) while any file on it is open for writing, as a running
  // coordinator's database is.
  bool remount_read_only() const;
  // Makes the kernel turn the file system read-only at once, as on an I/O
  // error (an ext4 error through /sys/fs/ext4/<device>/trigger_fs_error,
  // with errors=remount-ro): every later write fails with EROFS, open
  // files or not.
  void fail_to_read_only() const;
  bool read_only() const;  // the mount's options say ro or emergency_ro
  // Unmounts, repairs (e2fsck -fy, which clears the error the kernel
  // recorded) and mounts it again read-write: what an operator does after
  // the file system went read-only. REQUIRES: no process uses it.
  void remount_after_repair();

 private:
  void mount();
  std::string image_;
  std::string dir_;
  std::string device_;  // "loop3", for /sys/fs/ext4/
};

}  // namespace mg::testing
