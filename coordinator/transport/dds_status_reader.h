// Listens to the cluster's status topics over Cyclone DDS and assembles a
// StatusReport (coordinator/status/status.h) with source "cluster", for
// `morphogrid status` and `morphogrid watch` without a database (the
// StatusFeed of coordinator/status/status_source.h; open_cluster_status()
// makes the StatusSource over it):
//   mg_ground_status  the coordinator's latest status of every ground instance
//   mg_promotion      promotion events (elites of a finished ground into a pool)
//   mg_worker_status  every worker's announcement and load
// All three are TRANSIENT_LOCAL, so a reader started at any time gets the
// latest sample of every instance once discovery has matched the writers
// (well under a second on loopback). Configuration (interfaces, peers)
// comes from CYCLONEDDS_URI, e.g. deploy/dds/loopback.xml.
//
// What the report holds:
// - grounds: state, tournaments done/total, best and mean (empty when no
//   valid individual), the coordinator's latest message; the pool a ground
//   promoted into once its promotion was heard. Tier, task, vision, row id,
//   evaluations and the Tier-2 seed are not on the topics (empty).
// - an experiment's status is derived from the grounds heard: "running"
//   while one is waiting or running, else "failed" if one failed, else
//   "finished" (grounds the coordinator has not started yet are not
//   published, so this can run ahead of the database).
// - pools and promotions: from every event heard; a late reader gets only
//   the latest event per pool (KEEP_LAST(1) per experiment and pool).
// - workers: alive while the worker's status instance has a live writer
//   (it turns false within the liveliness lease of a killed worker, and on
//   a clean exit); busy when batches are in hand; evaluations = creatures
//   done; evaluations_per_s over the time this reader has listened (from
//   the first sample heard to now, empty before 0.5 s).
//
// What it heard is a StatusBoard (status_board.h), fed with what
// proto::wire::from_wire makes of every sample.
//
// Bounds (status_board.h): at most kMaxStatusGrounds ground instances, kMaxStatusWorkers
// workers and kMaxStatusPromotions promotion events are kept; beyond that
// the oldest dead workers and the oldest promotion events are dropped and
// new grounds ignored (dropped() counts them).
//
// Errors: a DDS call that failed (the message names it, with
// dds_strretcode; kInternal from create() and open_cluster_status() when
// DDS could not start). A malformed sample is skipped and counted
// (rejected()).
//
// Thread rules: one thread calls the methods.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include "coordinator/status/status.h"
#include "coordinator/status/status_source.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "coordinator/transport/status_board.h"
#include "proto/status.h"

namespace mg::coordinator {

class DdsStatusReader final : public StatusFeed {
 public:
  // `security`: empty, or an identity directory (an observer's is enough).
  static Result<std::unique_ptr<DdsStatusReader>> create(std::uint32_t domain = kDefaultDomain,
                                                         const std::string& security = {});
  ~DdsStatusReader() override;
  DdsStatusReader(const DdsStatusReader&) = delete;
  DdsStatusReader& operator=(const DdsStatusReader&) = delete;

  // Takes every sample that arrived, waiting up to `max_wait` in total for
  // more (returns after max_wait, or earlier once something arrived when
  // `until_data` is true).
  Status update(std::chrono::milliseconds max_wait, bool until_data = false) override;

  // Everything heard so far.
  StatusReport report() const override;

  std::uint64_t rejected() const;
  std::uint64_t dropped() const;

 private:
  struct Impl;
  explicit DdsStatusReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The status of the cluster on `domain` (all experiments, or the one given)
// as a StatusSource over a DdsStatusReader.
Result<std::unique_ptr<StatusSource>> open_cluster_status(std::uint32_t domain,
                                                          std::optional<std::int64_t> experiment,
                                                          const std::string& security = {});

}  // namespace mg::coordinator
