// The executables' allocator (CMake MG_MALLOC; docs/performance.md,
// "Allocator, row binds and ground starts"): when it is jemalloc,
// jemalloc's malloc is the one every allocation in the process goes to,
// not merely a library that is loaded.
#include <dlfcn.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace {

#if MG_MALLOC_JEMALLOC
TEST(Allocator, MallocIsJemallocs) {
  void* lib = dlopen("libjemalloc.so.2", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(lib, nullptr) << "libjemalloc.so.2 is not loaded";
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "malloc"), dlsym(lib, "malloc"));
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "free"), dlsym(lib, "free"));
  using Mallctl = int (*)(const char*, void*, std::size_t*, void*, std::size_t);
  auto mallctl = reinterpret_cast<Mallctl>(dlsym(lib, "mallctl"));
  ASSERT_NE(mallctl, nullptr);
  const char* version = nullptr;
  std::size_t size = sizeof version;
  ASSERT_EQ(mallctl("version", &version, &size, nullptr, 0), 0);
  EXPECT_EQ(std::string(version).substr(0, 2), "5.");
  // operator new reaches it too: jemalloc counts what this thread allocates.
  std::uint64_t* before_ptr = nullptr;
  size = sizeof before_ptr;
  ASSERT_EQ(mallctl("thread.allocatedp", &before_ptr, &size, nullptr, 0), 0);
  const std::uint64_t before = *before_ptr;
  auto* block = new char[1 << 20];
  block[0] = 1;
  EXPECT_GE(*before_ptr - before, std::uint64_t{1} << 20);
  delete[] block;
  dlclose(lib);
}
#else
TEST(Allocator, MallocIsJemallocs) { GTEST_SKIP() << "built with MG_MALLOC=system (or a sanitizer)"; }
#endif

}  // namespace
