#include "coordinator/store/sqlite_db.h"

#include <cstring>
#include <mutex>
#include <string>

namespace mg::coordinator::sqlite {
namespace {

const char* code_name(int primary) {
  switch (primary) {
    case SQLITE_FULL: return "SQLITE_FULL";
    case SQLITE_IOERR: return "SQLITE_IOERR";
    case SQLITE_READONLY: return "SQLITE_READONLY";
    case SQLITE_CANTOPEN: return "SQLITE_CANTOPEN";
    case SQLITE_CORRUPT: return "SQLITE_CORRUPT";
    case SQLITE_NOTADB: return "SQLITE_NOTADB";
    case SQLITE_BUSY: return "SQLITE_BUSY";
    case SQLITE_LOCKED: return "SQLITE_LOCKED";
    case SQLITE_NOMEM: return "SQLITE_NOMEM";
    case SQLITE_CONSTRAINT: return "SQLITE_CONSTRAINT";
    case SQLITE_PROTOCOL: return "SQLITE_PROTOCOL";
    default: return "SQLite error";
  }
}

bool is_file_system_failure(int primary) {
  return primary == SQLITE_FULL || primary == SQLITE_IOERR || primary == SQLITE_READONLY ||
         primary == SQLITE_CANTOPEN;
}

// The last operating-system failure SQLite logged on this thread
// (SQLITE_CONFIG_LOG), e.g. "os_unix.c:39861: (30) full_fsync(/d/x.db-wal)
// - Read-only file system": SQLite's one record of which call failed on
// which file with which errno (sqlite3_system_errno reads errno later,
// when it may have changed).
struct LoggedFailure {
  int code = 0;  // extended result code
  std::string text;
};
thread_local LoggedFailure t_logged;

void on_sqlite_log(void*, int code, const char* message) {
  const int primary = code & 0xff;
  if (primary != SQLITE_IOERR && primary != SQLITE_CANTOPEN) return;
  t_logged.code = code;
  t_logged.text = message != nullptr ? message : "";
}

// The logged failure of `rc` as "full_fsync(/d/x.db-wal): Input/output
// error (errno 5)" (SQLite's text "os_unix.c:N: (5) full_fsync(...) - ..."
// without its source position, and with the errno's own text, which
// SQLite's may lack); "" when none was logged for that code.
std::string take_logged(int rc) {
  std::string text;
  if (t_logged.code == rc) text = std::move(t_logged.text);
  t_logged = {};
  const std::size_t open = text.find(": (");
  const std::size_t close = open == std::string::npos ? open : text.find(") ", open);
  if (close == std::string::npos) return text;
  const std::string number = text.substr(open + 3, close - open - 3);
  if (number.empty() || number.size() > 4 || number.find_first_not_of("0123456789") != std::string::npos) return text;
  std::string call = text.substr(close + 2);
  call = call.substr(0, call.rfind(" - "));
  const int e = std::stoi(number);
  return call + ": " + std::strerror(e) + " (errno " + number + ")";
}

// The errno that SQLite kept for the failed call on the connection's
// write-ahead log (or rollback journal), else on the database file: a
// failed write is not logged, but its errno is kept by the file
// (SQLITE_FCNTL_LAST_ERRNO). 0: none.
int kept_errno(sqlite3* db) {
  if (db == nullptr) return 0;
  int e = 0;
  sqlite3_file* journal = nullptr;
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &journal) == SQLITE_OK && journal != nullptr &&
      journal->pMethods != nullptr && journal->pMethods->xFileControl(journal, SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK &&
      e != 0) {
    return e;
  }
  return sqlite3_file_control(db, "main", SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK ? e : 0;
}

// The SQL of a statement in a message: its start, enough to recognize it.
std::string sql_head(const std::string& sql) {
  constexpr std::size_t kShown = 72;
  return sql.size() <= kShown ? sql : sql.substr(0, kShown) + "...";
}

}  // namespace

Status failure(sqlite3* db, const std::string& path, std::string_view context, int rc) {
  const int primary = rc & 0xff;
  std::string text = path + ": ";
  if (!context.empty()) text += std::string(context) + ": ";
  text += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  text += std::string(" (") + code_name(primary) + ", code " + std::to_string(rc);
  // The system call that failed says which refusal it was (Read-only file
  // system, Input/output error); SQLITE_FULL needs no more.
  if (primary == SQLITE_IOERR || primary == SQLITE_CANTOPEN || primary == SQLITE_READONLY) {
    if (const std::string logged = take_logged(rc); !logged.empty()) {
      text += "; the system said: " + logged;
    } else if (const int e = kept_errno(db); e != 0) {
      text += std::string("; the system said: ") + std::strerror(e) + " (errno " + std::to_string(e) + ")";
    }
  }
  text += ")";
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) return Status::corruption(text);
  if (is_file_system_failure(primary)) return Status::io_error(text);
  return Status::internal(text);
}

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
    return Status::internal(path_ + ": binding a parameter of \"" + sql_head(sql_) + "\": " + sqlite3_errstr(rc));
  }
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Status s = failure(db_, path_, "\"" + sql_head(sql_) + "\"", rc);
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
  // The log callback (on_sqlite_log) has the same rule.
  static std::once_flag configured;
  std::call_once(configured, [] {
    (void)sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0);
    (void)sqlite3_config(SQLITE_CONFIG_LOG, on_sqlite_log, nullptr);
  });
  sqlite3* handle = nullptr;
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    Status s = failure(handle, path, "cannot open the database", rc);
    sqlite3_close(handle);
    // Whatever stopped the open, the file cannot be used: not bad content.
    return s.code() == Status::Code::kCorruption ? s : Status::io_error(s.message());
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
  sqlite3_free(msg);  // the connection's message (sqlite3_errmsg) is the same text
  if (rc == SQLITE_OK) return Status::ok();
  return failure(db_, path_, "\"" + sql_head(text) + "\"", rc);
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
  if (rc != SQLITE_OK) return error("preparing \"" + sql_head(std::string(sql)) + "\"", rc);
  auto owned = std::make_unique<Stmt>(db_, stmt, std::string(sql), path_);
  Stmt* raw = owned.get();
  cache_.emplace(std::string(sql), std::move(owned));
  return raw;
}

std::int64_t Db::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Db::changes() const { return sqlite3_changes(db_); }

Status Db::error(std::string_view context, int rc) const { return failure(db_, path_, context, rc); }

}  // namespace mg::coordinator::sqlite
