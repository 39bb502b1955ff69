// RAII owners of a SQLite connection and its prepared statements, every
// sqlite3_* return code checked and reported with sqlite3_errmsg. Internal
// to coordinator/store: the only header of the project that includes
// sqlite3.h, and only the store's .cc files include it.
//
// Thread rules: one Db per thread; statements belong to their Db.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "proto/status.h"

namespace mg::coordinator::sqlite {

// The Status of SQLite's failure `rc` on connection `db` (file `path`),
// "path: context: <SQLite's message> (SQLITE_IOERR, code 1034; the system
// said: (30) full_fsync(path-wal) - Read-only file system)", the last part
// from SQLite's log of the failed system call on this thread, when it
// logged one for this code. The code says whose fault it is: damaged
// file content (SQLITE_CORRUPT, SQLITE_NOTADB) is kCorruption, bad input
// (exit 2); the file system refusing a read or write (full, read-only,
// I/O error, cannot open) is kIoError, a run-time failure (exit 1);
// anything else kInternal.
Status failure(sqlite3* db, const std::string& path, std::string_view context, int rc);

class Stmt {
 public:
  // REQUIRES: `path` (the Db's) outlives the statement.
  Stmt(sqlite3* db, sqlite3_stmt* stmt, std::string sql, const std::string& path)
      : db_(db), stmt_(stmt), sql_(std::move(sql)), path_(path) {}
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // Binds parameter i (from 1). A failed bind is reported by the next step().
  Stmt& bind(int i, std::int64_t v);
  Stmt& bind(int i, std::uint64_t v) { return bind(i, static_cast<std::int64_t>(v)); }
  Stmt& bind(int i, int v) { return bind(i, std::int64_t{v}); }
  Stmt& bind(int i, bool v) { return bind(i, std::int64_t{v ? 1 : 0}); }
  Stmt& bind(int i, double v);
  Stmt& bind(int i, std::string_view v);
  Stmt& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Stmt& bind(int i, std::span<const std::uint8_t> v);
  Stmt& bind_null(int i);
  // Binds text or bytes without copying them (SQLITE_STATIC): for the row
  // writes of a step, whose data outlives the statement's run.
  // REQUIRES: `v` stays valid and unchanged until the next reset() (run()
  // resets).
  Stmt& bind_static(int i, std::string_view v);
  Stmt& bind_static(int i, std::span<const std::uint8_t> v);

  // One step: true when a row is ready, false when done.
  Result<bool> step();
  // Steps to completion (for statements returning no rows), then resets.
  Status run();
  // Resets and clears the bindings, ready for the next use (a statement
  // with nothing bound since its last reset is only reset).
  void reset();

  bool is_null(int col) const;
  std::int64_t col_int(int col) const;
  std::uint64_t col_u64(int col) const { return static_cast<std::uint64_t>(col_int(col)); }
  double col_double(int col) const;
  std::string col_text(int col) const;
  std::vector<std::uint8_t> col_blob(int col) const;
  int col_type(int col) const;
  int columns() const;  // of the result rows  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL

 private:
  void note(int rc);
  // `copy`: SQLITE_TRANSIENT (SQLite copies the bytes) or SQLITE_STATIC.
  Stmt& bind_text(int i, std::string_view v, sqlite3_destructor_type copy);
  Stmt& bind_blob(int i, std::span<const std::uint8_t> v, sqlite3_destructor_type copy);
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  std::string sql_;
  const std::string& path_;
  int bind_error_ = SQLITE_OK;
  bool bound_ = false;  // a parameter was bound since the last reset()
};

class Db {
 public:
  // Opens `path`; read-only never creates the file. Errors name the path.
  static Result<std::unique_ptr<Db>> open(const std::string& path, bool read_only);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  // Runs one or more statements without parameters.
  Status exec(std::string_view sql);
  // A prepared statement, compiled once per Db and reused (reset) after.
  Result<Stmt*> prepare(std::string_view sql);
  std::int64_t last_insert_rowid() const;
  int changes() const;
  // failure(db, path(), context, rc).
  Status error(std::string_view context, int rc) const;
  const std::string& path() const { return path_; }

 private:
  Db(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::string path_;
  std::map<std::string, std::unique_ptr<Stmt>, std::less<>> cache_;
};

}  // namespace mg::coordinator::sqlite
