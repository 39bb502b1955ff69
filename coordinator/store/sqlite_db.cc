#include "coordinator/store/sqlite_db.h"

#include <mutex>

namespace mg::coordinator::sqlite {

Stmt::~Stmt() { sqlite3_finalize(stmt_); }

void Stmt::note(int rc) {
  bound_ = true;
  if (rc != SQLITE_OK && bind_error_ == SQLITE_OK) bind_error_ = rc;
}

namespace {
// A zero-length blob is still a blob, not NULL.
constexpr std::uint8_t kEmptyBlob = 0;
const void* blob_data(std::span<const std::uint8_t> v) { return v.empty() ? &kEmptyBlob : v.data(); }
}  // namespace

Stmt& Stmt::bind(int i, std::int64_t v) {
  note(sqlite3_bind_int64(stmt_, i, v));
  return *this;
}

Stmt& Stmt::bind(int i, double v) {
  note(sqlite3_bind_double(stmt_, i, v));
  return *this;
}

Stmt& Stmt::bind_text(int i, std::string_view v, sqlite3_destructor_type copy) {
  note(sqlite3_bind_text64(stmt_, i, v.data(), v.size(), copy, SQLITE_UTF8));
  return *this;
}

Stmt& Stmt::bind_blob(int i, std::span<const std::uint8_t> v, sqlite3_destructor_type copy) {
  note(sqlite3_bind_blob64(stmt_, i, blob_data(v), v.size(), copy));
  return *this;
}

Stmt& Stmt::bind(int i, std::string_view v) { return bind_text(i, v, SQLITE_TRANSIENT); }
Stmt& Stmt::bind(int i, std::span<const std::uint8_t> v) { return bind_blob(i, v, SQLITE_TRANSIENT); }
Stmt& Stmt::bind_static(int i, std::string_view v) { return bind_text(i, v, SQLITE_STATIC); }
Stmt& Stmt::bind_static(int i, std::span<const std::uint8_t> v) { return bind_blob(i, v, SQLITE_STATIC); }

Stmt& Stmt::bind_null(int i) {
  note(sqlite3_bind_null(stmt_, i));
  return *this;
}

Result<bool> Stmt::step() {
  if (bind_error_ != SQLITE_OK) {
    const int rc = bind_error_;
    bind_error_ = SQLITE_OK;
    return Status::internal("binding a parameter of \"" + sql_ + "\": " + sqlite3_errstr(rc));
  }
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Status s = Status::internal(std::string(sqlite3_errmsg(db_)) + " (" + sqlite3_errstr(rc) + ") in \"" + sql_ + "\"");
  sqlite3_reset(stmt_);
  return s;
}

Status Stmt::run() {
  Result<bool> r = step();
  while (r.ok() && *r) r = step();
  reset();
  return r.ok() ? Status::ok() : r.status();
}

void Stmt::reset() {
  sqlite3_reset(stmt_);
  if (bound_) sqlite3_clear_bindings(stmt_);
  bound_ = false;
  bind_error_ = SQLITE_OK;
}

bool Stmt::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
int Stmt::col_type(int col) const { return sqlite3_column_type(stmt_, col); }
int Stmt::columns() const { return sqlite3_column_count(stmt_); }
std::int64_t Stmt::col_int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Stmt::col_double(int col) const { return sqlite3_column_double(stmt_, col); }

std::string Stmt::col_text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
}

std::vector<std::uint8_t> Stmt::col_blob(int col) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p == nullptr ? std::vector<std::uint8_t>() : std::vector<std::uint8_t>(p, p + n);
}

Result<std::unique_ptr<Db>> Db::open(const std::string& path, bool read_only) {
  // No memory statistics: they take a global mutex on every SQLite
  // allocation, and nothing here reads them. Must precede SQLite's
  // initialization; once SQLite is initialized the call is refused
  // (SQLITE_MISUSE) and changes nothing, so its result is not checked.
  static std::once_flag configured;
  std::call_once(configured, [] { (void)sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0); });
  sqlite3* handle = nullptr;
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = handle != nullptr ? sqlite3_errmsg(handle) : sqlite3_errstr(rc);
    sqlite3_close(handle);
    return Status::io_error(path + ": cannot open the database: " + msg);
  }
  sqlite3_extended_result_codes(handle, 1);
  return std::unique_ptr<Db>(new Db(handle, path));
}

Db::~Db() {
  cache_.clear();
  sqlite3_close(db_);
}

Status Db::exec(std::string_view sql) {
  char* msg = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &msg);
  if (rc == SQLITE_OK) return Status::ok();
  std::string m = msg != nullptr ? msg : sqlite3_errstr(rc);
  sqlite3_free(msg);
  return Status::internal(path_ + ": " + m + " (" + sqlite3_errstr(rc) + ")");
}

Result<Stmt*> Db::prepare(std::string_view sql) {
  auto it = cache_.find(sql);
  if (it != cache_.end()) {
    it->second->reset();
    return it->second.get();
  }
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                    &stmt, nullptr);
  if (rc != SQLITE_OK) return error("preparing \"" + std::string(sql) + "\"", rc);
  auto owned = std::make_unique<Stmt>(db_, stmt, std::string(sql));
  Stmt* raw = owned.get();
  cache_.emplace(std::string(sql), std::move(owned));
  return raw;
}

std::int64_t Db::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Db::changes() const { return sqlite3_changes(db_); }

Status Db::error(std::string_view context, int rc) const {
  return Status::internal(path_ + ": " + std::string(context) + ": " + sqlite3_errmsg(db_) + " (" +
                          sqlite3_errstr(rc) + ")");
}

}  // namespace mg::coordinator::sqlite
