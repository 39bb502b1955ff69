// The dashboard's HTTP server (docs/cli.md "Dashboard"): one web page with
// the topology as a graph of tiers, pools and ground groups (the instances
// of one ground name), live fitness curves per group, a group's replicas
// on demand, the workers and a 3-D replay panel, plus the JSON it reads.
//
// Endpoints (GET only):
//   /                       the page (web/dashboard.html)
//   /assets/<name>          a built-in asset (web/assets.h), 404 if none
//   /api/status             the status model (coordinator/status/status.h)
//                           as JSON; "workers" replaced by live_workers()
//                           when that function is given, and "rejected" =
//                           live_rejections() (refused messages by type and
//                           kind) when that one is
//   /api/curve?ground=ID    a ground's fitness curve:
//                           {"ground": ID, "points": [{"tournaments", "evaluated",
//                           "valid", "best", "mean"}]} (best/mean null when none valid)
//   /api/groups[?experiment=ID]  the grouped view: grounds grouped by
//                           ground name, one summary per name
//                           (dashboard_data.h); "workers" as /api/status's
//   /api/group?experiment=ID&name=NAME        one group's replicas
//   /api/group-curve?experiment=ID&name=NAME  its summary fitness curve
//   /api/replay?individual=ID  replay_json(ID) as it is (application/json)
// The page reads /api/groups, and one group's documents only while that
// group is open, so what it fetches grows with the number of ground names,
// not of instances.
// Errors are JSON {"error": "..."}: 400 for a malformed or missing query
// parameter, 404 for an unknown id, name, path or asset, 405 for other methods,
// 500 when the database cannot be read (e.g. it is being created).
//
// Every request opens its own read-only Store on db_path (the Store is
// single-thread; in WAL mode readers never block the coordinator's
// writer), so the server threads share nothing mutable.
//
// Thread rules: start() and the destructor from one thread; the sources'
// functions are called from the server's threads, concurrently with the
// caller's thread, so they must be thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "proto/status.h"

namespace httplib {
class Server;
}

namespace mg::coordinator {

struct DashboardSources {
  std::string db_path;                                                    // REQUIRES: non-empty
  std::function<nlohmann::json()> live_workers;                           // optional
  std::function<nlohmann::json()> live_rejections;                        // optional
  std::function<Result<std::string>(std::int64_t individual_id)> replay_json;  // optional: 404 without
};

class Dashboard {
 public:
  // Binds host:port (port 0: any free port) and serves on a thread of its
  // own until destroyed. host is given as is to bind(); policy about which
  // addresses are allowed is the caller's (coordinator/service/dashboard_wiring.h).
  // kIoError naming the address when it cannot be bound.
  static Result<std::unique_ptr<Dashboard>> start(const std::string& host, int port, DashboardSources sources);
  // Stops the server and joins its thread.
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // The bound port (the one chosen when started with 0).
  int port() const { return port_; }
  const std::string& host() const { return host_; }

 private:
  Dashboard(std::unique_ptr<httplib::Server> server, std::string host, int port);

  std::unique_ptr<httplib::Server> server_;
  std::string host_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace mg::coordinator
