// Small owners for Cyclone DDS handles and the error rule of
// docs/architecture.md, "DDS rules":
// every dds_* return code is checked and reported with dds_strretcode. Only
// the transport parts include this header.
//
// Thread rules: an Entity or Qos is owned by one thread. EventFd::notify()
// may be called from any thread (it is what DDS listeners call).
#pragma once

#include <cstdint>
#include <string_view>

#include <dds/dds.h>

#include "proto/status.h"

namespace mg::proto::dds {

// Ok when rc >= 0, else Status::internal("<what>: <dds_strretcode(rc)>").
Status check(dds_return_t rc, std::string_view what);

// Owns one DDS entity (participant, topic, reader, writer, ...): deleted
// with dds_delete, which also deletes its children.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

// Wraps the result of a dds_create_*() call: the entity, or the error.
Result<Entity> make_entity(dds_entity_t rc, std::string_view what);

// Owns a dds_qos_t.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// Owns a dds_listener_t.
class Listener {
 public:
  explicit Listener(void* arg) : listener_(dds_create_listener(arg)) {}
  ~Listener() { dds_delete_listener(listener_); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  dds_listener_t* get() const { return listener_; }

 private:
  dds_listener_t* listener_;
};

// An eventfd that listeners make readable, so a poll() loop wakes when DDS
// has something. drain() resets it.
class EventFd {
 public:
  EventFd();
  ~EventFd();
  EventFd(const EventFd&) = delete;
  EventFd& operator=(const EventFd&) = delete;
  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void notify() const;
  void drain() const;
  // Listener callbacks; `arg` is the EventFd.
  static void on_data_available(dds_entity_t entity, void* arg);
  static void on_publication_matched(dds_entity_t entity, dds_publication_matched_status_t status,
                                     void* arg);

 private:
  int fd_;
};

// Takes every sample `reader` holds, in chunks of 64, calling
// fn(sample, info) for each (check info.valid_data for samples that carry
// data); loans are returned before the next chunk. Errors name `what`.
template <typename Sample, typename Fn>
Status take_all(dds_entity_t reader, std::string_view what, Fn&& fn) {
  constexpr std::uint32_t kChunk = 64;
  void* samples[kChunk] = {};
  dds_sample_info_t infos[kChunk];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kChunk, kChunk);
    if (n < 0) return check(n, what);
    for (dds_return_t i = 0; i < n; ++i) fn(*static_cast<const Sample*>(samples[i]), infos[i]);
    if (n > 0) MG_RETURN_IF_ERROR(check(dds_return_loan(reader, samples, n), "dds_return_loan"));
    if (n < static_cast<dds_return_t>(kChunk)) return Status::ok();
  }
}

// QoS of the runtime's topics (the .idl files document them).
void set_event_qos(const Qos& qos);   // RELIABLE, KEEP_ALL, VOLATILE (batches, results)
void set_status_qos(const Qos& qos);  // RELIABLE, KEEP_LAST(1), TRANSIENT_LOCAL (statuses)
// The liveliness lease of a worker's status writer [s] (AUTOMATIC).
inline constexpr double kWorkerLivelinessLeaseS = 2.0;

}  // namespace mg::proto::dds
