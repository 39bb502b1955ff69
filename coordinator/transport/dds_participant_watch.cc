#include "coordinator/transport/dds_participant_watch.h"

#include <algorithm>

#include "proto/idl/dds_handle.h"

namespace mg::coordinator {

namespace dds = proto::dds;

namespace {

// At most this many participants are followed at once: a flood of fake
// SPDP announcements cannot grow the map without bound (those beyond it
// are not counted).
constexpr std::size_t kMaxFollowed = 4096;

std::array<std::uint8_t, 12> prefix_of(const dds_guid_t& guid) {
  std::array<std::uint8_t, 12> p{};
  std::copy_n(guid.v, p.size(), p.begin());
  return p;
}

}  // namespace

Result<std::unique_ptr<DdsParticipantWatch>> DdsParticipantWatch::create(dds_entity_t participant,
                                                                         Clock::duration grace) {
  const dds_entity_t p = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(p, "dds_create_reader DCPSParticipant"));
  const dds_entity_t pub = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(pub, "dds_create_reader DCPSPublication"));
  const dds_entity_t sub = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(sub, "dds_create_reader DCPSSubscription"));
  return std::unique_ptr<DdsParticipantWatch>(new DdsParticipantWatch(p, pub, sub, grace));
}

Status DdsParticipantWatch::take_endpoints(dds_entity_t reader, const char* what, Clock::time_point now) {
  return dds::take_all<dds_builtintopic_endpoint_t>(
      reader, what, [&](const dds_builtintopic_endpoint_t& e, const dds_sample_info_t& info) {
        if (!info.valid_data || info.instance_state != DDS_IST_ALIVE) return;
        const auto key = prefix_of(e.participant_key);
        auto it = seen_.find(key);
        if (it == seen_.end()) {
          if (seen_.size() >= kMaxFollowed) return;
          it = seen_.emplace(key, Seen{now}).first;
        }
        it->second.endpoints = true;
      });
}

Status DdsParticipantWatch::take(Clock::time_point now) {
  MG_RETURN_IF_ERROR(dds::take_all<dds_builtintopic_participant_t>(
      participants_, "dds_take DCPSParticipant",
      [&](const dds_builtintopic_participant_t& p, const dds_sample_info_t& info) {
        const auto key = prefix_of(p.key);
        if (info.instance_state != DDS_IST_ALIVE) {
          seen_.erase(key);
          return;
        }
        if (info.valid_data && seen_.size() < kMaxFollowed) seen_.emplace(key, Seen{now});
      }));
  MG_RETURN_IF_ERROR(take_endpoints(publications_, "dds_take DCPSPublication", now));
  return take_endpoints(subscriptions_, "dds_take DCPSSubscription", now);
}

Result<std::uint64_t> DdsParticipantWatch::refused(Clock::time_point now) {
  MG_RETURN_IF_ERROR(take(now));
  for (auto& [key, s] : seen_) {
    if (!s.endpoints && !s.counted && now - s.first >= grace_) {
      s.counted = true;
      ++refused_;
    }
  }
  return refused_;
}

}  // namespace mg::coordinator
