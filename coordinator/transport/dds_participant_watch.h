// Counts the participants that DDS Security keeps out (docs/security.md,
// "What is counted").
//
// Cyclone lists every participant it discovers in the builtin topic
// DCPSParticipant, an unauthenticated one too (its SPDP is read, then
// every endpoint it has is refused). A participant that authenticates is
// followed, within a handshake, by its endpoints in DCPSPublication and
// DCPSSubscription; one without an identity from the cluster's CA, or
// whose handshake fails, never has any. So: a participant seen for
// `grace` with no endpoint is counted as refused, once. Every morphogrid
// process has endpoints from its start, so none of them is counted.
//
// Only meaningful on a secured participant (without security every
// endpoint is matched).
//
// Thread rules: one thread.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>

#include <dds/dds.h>

#include "proto/status.h"

namespace mg::coordinator {

class DdsParticipantWatch {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kDefaultGrace{10};

  // Readers of the three builtin topics on `participant` (not owned; the
  // readers are its children). Errors: a reader could not be made.
  static Result<std::unique_ptr<DdsParticipantWatch>> create(dds_entity_t participant,
                                                             Clock::duration grace = kDefaultGrace);

  // Takes what the builtin readers hold, then the refused count so far.
  Result<std::uint64_t> refused(Clock::time_point now = Clock::now());

 private:
  using Prefix = std::array<std::uint8_t, 12>;  // a GUID's participant part
  struct Seen {
    Clock::time_point first;
    bool endpoints = false;
    bool counted = false;
  };
  DdsParticipantWatch(dds_entity_t participants, dds_entity_t publications, dds_entity_t subscriptions,
                      Clock::duration grace)
      : participants_(participants), publications_(publications), subscriptions_(subscriptions), grace_(grace) {}
  Status take(Clock::time_point now);
  Status take_endpoints(dds_entity_t reader, const char* what, Clock::time_point now);

  dds_entity_t participants_;
  dds_entity_t publications_;
  dds_entity_t subscriptions_;
  Clock::duration grace_;
  std::map<Prefix, Seen> seen_;  // participants alive now
  std::uint64_t refused_ = 0;
};

}  // namespace mg::coordinator
