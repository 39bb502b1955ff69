// Looks into a morphogrid database from the test process, with plain
// SQLite (independent of the Store): one integer, the integrity check, and
// changes made on purpose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace mg::testing {

// A single integer from a query on `db` opened read-only; nullopt when the
// file or the table does not exist yet.
std::optional<std::int64_t> query_int(const std::string& db, const std::string& sql);
// PRAGMA integrity_check on a read-write connection (which also recovers
// the WAL of a killed writer): "ok" or the first problem.
std::string integrity_check(const std::string& db);
// Runs SQL that changes the database (to age it on purpose).
void exec_sql(const std::string& db, const std::string& sql);

}  // namespace mg::testing
