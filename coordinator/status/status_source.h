// Where `morphogrid status` and `watch` get their StatusReport from: a
// database opened read-only (status_from_store, status.h), or the cluster's
// DDS status topics (coordinator/transport/dds_status_reader.h). Either way
// the file is never changed.
//
// Errors of open_database(): no such file (kNotFound naming the path); not
// a morphogrid database or another schema version (kInvalidArgument, from
// Store::open); an unknown experiment id (kNotFound). Of open_cluster():
// DDS could not start (kInternal). Of read(): an unknown experiment id
// (kNotFound: for the cluster, no status of that experiment was heard), a
// store read or a DDS call that failed.
//
// Thread rules: one thread uses a source.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "coordinator/status/status.h"
#include "proto/status.h"

namespace mg::coordinator {

class DdsStatusReader;

class StatusSource {
 public:
  static Result<std::unique_ptr<StatusSource>> open_database(const std::string& path,
                                                             std::optional<std::int64_t> experiment);
  static Result<std::unique_ptr<StatusSource>> open_cluster(std::uint32_t domain,
                                                            std::optional<std::int64_t> experiment);
  ~StatusSource();
  StatusSource(const StatusSource&) = delete;
  StatusSource& operator=(const StatusSource&) = delete;

  bool is_cluster() const { return reader_ != nullptr; }

  // The report now. The cluster is listened to for `listen` first
  // (returning early once something arrived when `until_data`); a
  // database is read at once.
  Result<StatusReport> read(std::chrono::milliseconds listen = std::chrono::milliseconds(0), bool until_data = false);

 private:
  StatusSource(std::unique_ptr<Store> store, std::unique_ptr<DdsStatusReader> reader,
               std::optional<std::int64_t> experiment);
  std::unique_ptr<Store> store_;
  std::unique_ptr<DdsStatusReader> reader_;
  std::optional<std::int64_t> experiment_;
};

}  // namespace mg::coordinator
