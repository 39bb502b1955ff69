// The store's SQL schema, version kSchemaVersion, documented table by table
// in docs/schema.md. A database made by another version is refused (never
// migrated silently). kSchemaVersion is the one place the number is
// written: the SQL, the check at open, `morphogrid --version` and the tests
// take it from here.
#pragma once

#include <cstdint>
#include <string>

namespace mg::coordinator {

inline constexpr int kSchemaVersion = 4;
// PRAGMA application_id of every morphogrid database: "MGRD".
inline constexpr std::int32_t kApplicationId = 0x4D475244;

// The CREATE statements (tables, indices, views), run in one transaction on
// a new database; they also set PRAGMA user_version and meta.schema_version.
std::string schema_sql();

}  // namespace mg::coordinator
