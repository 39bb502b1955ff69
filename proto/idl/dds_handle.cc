#include "proto/idl/dds_handle.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace mg::proto::dds {

Status check(dds_return_t rc, std::string_view what) {
  if (rc >= 0) return Status::ok();
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
    return Status::internal(std::string(what) +
                            ": not allowed by this identity's permissions (docs/security.md, \"Roles\")");
  }
  return Status::internal(std::string(what) + ": " + dds_strretcode(rc));
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::reset() {
  if (handle_ > 0) {
    // Deleting can only fail for a handle that is already gone (its parent
    // was deleted first): nothing is left to release then.
    (void)dds_delete(handle_);
  }
  handle_ = 0;
}

Result<Entity> make_entity(dds_entity_t rc, std::string_view what) {
  if (rc < 0) return check(rc, what);
  return Entity(rc);
}

EventFd::EventFd() : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

EventFd::~EventFd() {
  if (fd_ >= 0) close(fd_);
}

void EventFd::notify() const {
  const std::uint64_t one = 1;
  // A full counter (2^64 - 2 notifications pending) still reads as ready.
  (void)!write(fd_, &one, sizeof one);
}

void EventFd::drain() const {
  std::uint64_t value = 0;
  (void)!read(fd_, &value, sizeof value);
}

void EventFd::on_data_available(dds_entity_t entity, void* arg) {
  (void)entity;
  static_cast<const EventFd*>(arg)->notify();
}

void EventFd::on_publication_matched(dds_entity_t entity, dds_publication_matched_status_t status,
                                     void* arg) {
  (void)entity;
  (void)status;
  static_cast<const EventFd*>(arg)->notify();
}

void set_event_qos(const Qos& qos) {
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
}

void set_status_qos(const Qos& qos) {
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
}

}  // namespace mg::proto::dds
