// The SQLite wrapper (coordinator/store/sqlite_db.h): binding without a
// copy, and statements that come back from the cache with nothing bound.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/store/sqlite_db.h"
#include "tests/support/test_dir.h"

namespace mg::coordinator::sqlite {
namespace {

struct Fixture {
  mg::testing::TestDir dir;
  std::unique_ptr<Db> db;
  Fixture() {
    auto opened = Db::open(dir.file("t.db"), false);
    EXPECT_TRUE(opened.ok()) << opened.status().message();
    db = std::move(opened).value();
    EXPECT_TRUE(db->exec("CREATE TABLE t (k INTEGER, s TEXT, b BLOB)").is_ok());
  }
  // "s|typeof(b)|hex(b)" of row k.
  std::string row(int k) {
    auto q = db->prepare("SELECT s, typeof(b), hex(b) FROM t WHERE k = ?1");
    EXPECT_TRUE(q.ok());
    (*q)->bind(1, k);
    auto has = (*q)->step();
    EXPECT_TRUE(has.ok() && *has);
    std::string out = ((*q)->is_null(0) ? "NULL" : (*q)->col_text(0)) + "|" + (*q)->col_text(1) + "|" + (*q)->col_text(2);
    (*q)->reset();
    return out;
  }
};

TEST(SqliteStmt, BindStaticStoresTheBytesNotThePointer) {
  Fixture f;
  auto ins = f.db->prepare("INSERT INTO t (k, s, b) VALUES (?1, ?2, ?3)");
  ASSERT_TRUE(ins.ok());
  std::string text = "digest";
  std::vector<std::uint8_t> bytes = {0x01, 0xAB};
  (*ins)->bind(1, 1).bind_static(2, text).bind_static(3, std::span<const std::uint8_t>(bytes));
  ASSERT_TRUE((*ins)->run().is_ok());
  // The caller's buffers may change once run() has returned.
  text = "changed";
  bytes = {0xFF};
  EXPECT_EQ(f.row(1), "digest|blob|01AB");
  // An empty blob is a blob, not NULL, either way it is bound.
  (*ins)->bind(1, 2).bind_static(2, text).bind_static(3, std::span<const std::uint8_t>());
  ASSERT_TRUE((*ins)->run().is_ok());
  EXPECT_EQ(f.row(2), "changed|blob|");
}

TEST(SqliteStmt, RunClearsTheBindingsOfTheNextUse) {
  Fixture f;
  {
    auto ins = f.db->prepare("INSERT INTO t (k, s, b) VALUES (?1, ?2, ?3)");
    ASSERT_TRUE(ins.ok());
    const std::string text = "first";
    (*ins)->bind(1, 1).bind_static(2, text).bind(3, std::span<const std::uint8_t>());
    ASSERT_TRUE((*ins)->run().is_ok());
  }
  // The same statement from the cache, with only k bound: s and b are NULL,
  // not the previous use's values (nor a pointer into a dead buffer).
  auto again = f.db->prepare("INSERT INTO t (k, s, b) VALUES (?1, ?2, ?3)");
  ASSERT_TRUE(again.ok());
  (*again)->bind(1, 2);
  ASSERT_TRUE((*again)->run().is_ok());
  EXPECT_EQ(f.row(2), "NULL|null|");
  // Nothing bound at all since the last reset: every parameter is NULL.
  ASSERT_TRUE((*again)->run().is_ok());
  auto count = f.db->prepare("SELECT count(*) FROM t WHERE k IS NULL AND s IS NULL AND b IS NULL");
  ASSERT_TRUE(count.ok());
  auto has = (*count)->step();
  ASSERT_TRUE(has.ok() && *has);
  EXPECT_EQ((*count)->col_int(0), 1);
}

}  // namespace
}  // namespace mg::coordinator::sqlite
