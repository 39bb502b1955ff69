#include "coordinator/status/status_source.h"

#include <sys/stat.h>

#include <algorithm>

#include "proto/assert.h"

namespace mg::coordinator {

StatusSource::StatusSource(std::unique_ptr<Store> store, std::unique_ptr<StatusFeed> feed,
                           std::optional<std::int64_t> experiment)
    : store_(std::move(store)), feed_(std::move(feed)), experiment_(experiment) {}

StatusSource::~StatusSource() = default;

Result<std::unique_ptr<StatusSource>> StatusSource::open_database(const std::string& path,
                                                                  std::optional<std::int64_t> experiment) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Status::not_found(path + ": no such database file");
  if (!S_ISREG(st.st_mode)) return Status::invalid_argument(path + ": not a regular file");
  auto store = Store::open(path, Store::Mode::kReadOnly);
  MG_RETURN_IF_ERROR(store);
  if (experiment) {
    auto row = (*store)->experiment(*experiment);
    if (!row.ok()) {
      if (row.status().code() == Status::Code::kNotFound) {
        return Status::not_found(path + ": no experiment with id " + std::to_string(*experiment));
      }
      return row.status();
    }
  }
  return std::unique_ptr<StatusSource>(new StatusSource(std::move(store).value(), nullptr, experiment));
}

std::unique_ptr<StatusSource> StatusSource::open_feed(std::unique_ptr<StatusFeed> feed,
                                                      std::optional<std::int64_t> experiment) {
  MG_ASSERT(feed != nullptr, "StatusSource::open_feed without a feed");
  return std::unique_ptr<StatusSource>(new StatusSource(nullptr, std::move(feed), experiment));
}

Result<StatusReport> StatusSource::read(std::chrono::milliseconds listen, bool until_data) {
  if (store_) return status_from_store(*store_, experiment_);
  MG_RETURN_IF_ERROR(feed_->update(listen, until_data));
  StatusReport report = feed_->report();
  if (experiment_) {
    auto& e = report.experiments;
    e.erase(std::remove_if(e.begin(), e.end(), [&](const ExperimentStatus& x) { return x.id != *experiment_; }),
            e.end());
    if (e.empty()) return Status::not_found("no status of experiment " + std::to_string(*experiment_) + " heard");
  }
  return report;
}

}  // namespace mg::coordinator
