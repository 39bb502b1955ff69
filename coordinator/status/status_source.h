// Where `morphogrid status` and `watch` get their StatusReport from: a
// database opened read-only (status_from_store, status.h), or a live feed,
// the cluster's DDS status topics (open_cluster_status() in
// coordinator/transport/dds_status_reader.h builds that source). Either way
// the file is never changed. This part sees the feed only through the
// StatusFeed interface, so it does not depend on the transport.
//
// Errors of open_database(): no such file (kNotFound naming the path); not
// a morphogrid database or another schema version (kInvalidArgument, from
// Store::open); an unknown experiment id (kNotFound). Of read(): an unknown
// experiment id (kNotFound: for a feed, no status of that experiment was
// heard), a store read or a feed update (e.g. a DDS call) that failed.
//
// Thread rules: one thread uses a source, and a feed is called only by the
// source that owns it.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "coordinator/status/status.h"
#include "proto/status.h"

namespace mg::coordinator {

// A live source of status reports that accumulates what it heard (the
// cluster's status topics: DdsStatusReader).
class StatusFeed {
 public:
  virtual ~StatusFeed() = default;
  // Takes what arrived, waiting up to `max_wait` in total for more
  // (returning earlier once something arrived when `until_data`).
  virtual Status update(std::chrono::milliseconds max_wait, bool until_data = false) = 0;
  // Everything heard so far.
  virtual StatusReport report() const = 0;
};

class StatusSource {
 public:
  static Result<std::unique_ptr<StatusSource>> open_database(const std::string& path,
                                                             std::optional<std::int64_t> experiment);
  // REQUIRES: feed is not null.
  static std::unique_ptr<StatusSource> open_feed(std::unique_ptr<StatusFeed> feed,
                                                 std::optional<std::int64_t> experiment);
  ~StatusSource();
  StatusSource(const StatusSource&) = delete;
  StatusSource& operator=(const StatusSource&) = delete;

  // True for a live feed (the cluster), false for a database.
  bool is_cluster() const { return feed_ != nullptr; }

  // The report now. A feed is listened to for `listen` first
  // (returning early once something arrived when `until_data`); a
  // database is read at once.
  Result<StatusReport> read(std::chrono::milliseconds listen = std::chrono::milliseconds(0), bool until_data = false);

 private:
  StatusSource(std::unique_ptr<Store> store, std::unique_ptr<StatusFeed> feed,
               std::optional<std::int64_t> experiment);
  std::unique_ptr<Store> store_;
  std::unique_ptr<StatusFeed> feed_;
  std::optional<std::int64_t> experiment_;
};

}  // namespace mg::coordinator
