// Store: the checks at open of Check::kVerify (docs/reliability.md, "Disk
// and database faults"). A damaged file is refused before anything reads
// a row of it, so `run` never resumes from a row read wrong and the read
// commands never print figures made from one; every refusal is
// kCorruption (exit 2) naming the file and what is wrong.
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/store/sqlite_db.h"
#include "coordinator/store/store.h"
#include "proto/genome/binary_codec.h"

namespace mg::coordinator {
namespace {

// SQLite's file header (https://sqlite.org/fileformat.html, "The Database
// Header"): the page size at offset 16 (big-endian u16, 1 meaning 65536),
// the page count at 28, valid when the change counter at 24 equals the
// "version valid for" number at 92.
struct FileHeader {
  std::uint32_t page_size = 0;
  std::uint32_t pages = 0;
  bool pages_valid = false;
};

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

bool read_header(const std::string& path, FileHeader& h) {
  unsigned char b[100];
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  const bool whole = std::fread(b, 1, sizeof b, f) == sizeof b;
  std::fclose(f);
  // Not a SQLite file at all: SQLite itself says so when it reads it.
  if (!whole || std::memcmp(b, "SQLite format 3", 16) != 0) return false;
  const std::uint32_t size = (std::uint32_t{b[16]} << 8) | b[17];
  h.page_size = size == 1 ? 65536 : size;
  h.pages = be32(b + 28);
  h.pages_valid = h.pages > 0 && be32(b + 24) == be32(b + 92);
  return true;
}

// The first bytes (magic and format version) that every blob of a column
// starts with, taken from the encoder itself so the check and the codec
// cannot disagree.
std::vector<std::uint8_t> head_of(std::vector<std::uint8_t> encoded, std::size_t n) {
  encoded.resize(n);
  return encoded;
}

}  // namespace

Status Store::verify() const {
  const auto guard = lock();
  MG_RETURN_IF_ERROR(verify_pages());
  return verify_blob_formats();
}

// A file cut short: cheap to see from its length and header, before
// SQLite reads a page (which would report it less plainly). Runs first,
// before the schema is read.
Status Store::verify_length() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    return Status::io_error(path_ + ": cannot stat the database: " + std::strerror(errno));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  FileHeader h;
  // An empty file (a new database) or not a SQLite file at all: left to
  // check_schema, which creates the schema or has SQLite refuse the file.
  if (size == 0 || !read_header(path_, h) || h.page_size < 512) return Status::ok();
  if (size % h.page_size != 0) {
    return Status::corruption(path_ + ": the file is " + std::to_string(size) + " bytes, not a whole number of its " +
                              std::to_string(h.page_size) + "-byte pages: it was cut short (truncated)");
  }
  // With a write-ahead log the file may lag behind the header of the
  // latest commit (the log holds the rest), so the count is compared only
  // without one.
  struct stat wal {};
  const bool has_log = ::stat((path_ + "-wal").c_str(), &wal) == 0 && wal.st_size > 0;
  if (!has_log && h.pages_valid && size < std::uint64_t{h.pages} * h.page_size) {
    return Status::corruption(path_ + ": the file has " + std::to_string(size / h.page_size) + " pages, its header " +
                              std::to_string(h.pages) + ": it was cut short (truncated)");
  }
  return Status::ok();
}

Status Store::verify_pages() const {
  // quick_check: every page of every b-tree readable and well formed,
  // records well formed, NOT NULL and CHECK constraints held; it leaves
  // out only the comparison of each index with its table (integrity_check),
  // which costs several times as much (docs/reliability.md).
  auto st = db_->prepare("PRAGMA quick_check(5)");
  MG_RETURN_IF_ERROR(st);
  std::vector<std::string> problems;
  for (;;) {
    auto row = (*st)->step();
    if (!row.ok()) {
      if (row.status().code() == Status::Code::kIoError) return row.status();
      std::string why = row.status().message();
      if (why.rfind(path_ + ": ", 0) == 0) why.erase(0, path_.size() + 2);
      return Status::corruption(path_ + ": the database is damaged: " + why +
                                "; restore it from a copy, or start a new database");
    }
    if (!*row) break;
    // One line per problem ("*** in database main ***\nPage 28: ...").
    std::string problem = (*st)->col_text(0);
    std::replace(problem.begin(), problem.end(), '\n', ' ');
    problems.push_back(std::move(problem));
  }
  (*st)->reset();
  if (problems.size() == 1 && problems.front() == "ok") return Status::ok();
  std::string text;
  for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
  return Status::corruption(path_ + ": the database is damaged (PRAGMA quick_check: " + text +
                            "); restore it from a copy, or start a new database");
}

Status Store::verify_blob_formats() const {
  struct Column {
    const char* find;  // the first row whose blob does not start with ?1
    const char* read;  // that row's blob, by id
    const char* table;
    const char* column;
    bool genome;  // else a GA state snapshot
    std::vector<std::uint8_t> head;
  };
  const Column columns[] = {
      {"SELECT id FROM individuals WHERE substr(genome, 1, ?2) <> ?1 ORDER BY id LIMIT 1",
       "SELECT genome FROM individuals WHERE id = ?1", "individuals", "genome", true,
       head_of(proto::encode_genome(proto::Genome{}), 4)},
      {"SELECT ground_id FROM ground_states WHERE substr(state, 1, ?2) <> ?1 ORDER BY ground_id LIMIT 1",
       "SELECT state FROM ground_states WHERE ground_id = ?1", "ground_states", "state", false,
       head_of(encode_snapshot(GaState{}), 5)},
  };
  for (const Column& c : columns) {
    auto find = db_->prepare(c.find);
    MG_RETURN_IF_ERROR(find);
    (*find)->bind(1, std::span<const std::uint8_t>(c.head)).bind(2, static_cast<std::int64_t>(c.head.size()));
    auto row = (*find)->step();
    MG_RETURN_IF_ERROR(row);
    const std::int64_t id = *row ? (*find)->col_int(0) : 0;
    const bool found = *row;
    (*find)->reset();
    if (!found) continue;
    auto read = db_->prepare(c.read);
    MG_RETURN_IF_ERROR(read);
    (*read)->bind(1, id);
    MG_RETURN_IF_ERROR((*read)->step());
    const std::vector<std::uint8_t> blob = (*read)->col_blob(0);
    (*read)->reset();
    // The decoder says what is wrong (a future format version, a bad magic).
    std::string why = "it does not start with the expected magic and format version";
    if (c.genome) {
      if (auto g = proto::decode_genome(blob); !g.ok()) why = g.status().message();
    } else if (auto s = decode_snapshot(blob); !s.ok()) {
      why = s.status().message();
    }
    return Status::corruption(path_ + ": " + c.table + " row " + std::to_string(id) + ": " + c.column + ": " + why +
                              "; this build of morphogrid cannot read it");
  }
  return Status::ok();
}

}  // namespace mg::coordinator
