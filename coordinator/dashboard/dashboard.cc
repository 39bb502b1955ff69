// The dashboard's HTTP server (dashboard.h): routes, JSON errors, the
// server thread. The JSON documents themselves are built in
// dashboard_data.cc.
#include "coordinator/dashboard/dashboard.h"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <exception>
#include <string_view>
#include <utility>

#include "coordinator/dashboard/dashboard_data.h"
#include "coordinator/store/store.h"
#include "web/assets.h"

namespace mg::coordinator {
namespace {

// httplib serves a keep-alive connection on one thread until it closes:
// more threads than a browser's connections to one host (6 in Chromium),
// so that a page's parallel requests (its assets, one curve per ground
// name) never wait for an idle connection to time out, and a short idle
// timeout for when more clients than that are connected.
constexpr std::size_t kServerThreads = 8;
constexpr time_t kKeepAliveIdleSeconds = 1;
constexpr std::size_t kMaxPayload = 64 * 1024;  // requests carry no bodies
constexpr std::size_t kMaxGroundName = 64;      // coordinator/topology/topology.h kMaxNameLength

std::string dump(const nlohmann::json& j) {
  // Labels come from user topologies: never throw on invalid UTF-8.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void send_json(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(dump(j), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, {{"error", message}});
}

// HTTP status for a failed Result: unknown ids are 404, bad input 400,
// the rest (database unreadable) 500.
int http_status(const Status& s) {
  switch (s.code()) {
    case Status::Code::kNotFound: return 404;
    case Status::Code::kInvalidArgument:
    case Status::Code::kOverBudget: return 400;
    default: return 500;
  }
}

std::string_view content_type(std::string_view name) {
  auto ends_with = [&](std::string_view ext) {
    return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext;
  };
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".html")) return "text/html; charset=utf-8";
  return "application/octet-stream";
}

// A query parameter that must be a decimal integer in [1, 2^63).
Result<std::int64_t> id_param(const httplib::Request& req, const std::string& key) {
  if (!req.has_param(key)) return Status::invalid_argument("missing query parameter \"" + key + "\"");
  if (req.get_param_value_count(key) != 1) {
    return Status::invalid_argument("query parameter \"" + key + "\" given more than once");
  }
  const std::string text = req.get_param_value(key);
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || value < 1) {
    return Status::invalid_argument(key + ": must be a positive integer id, got \"" + text + "\"");
  }
  return value;
}

// A query parameter that must be a ground name as topologies spell them
// ([A-Za-z0-9_-], 1 to 64 characters; docs/topology.md).
Result<std::string> name_param(const httplib::Request& req, const std::string& key) {
  if (!req.has_param(key)) return Status::invalid_argument("missing query parameter \"" + key + "\"");
  if (req.get_param_value_count(key) != 1) {
    return Status::invalid_argument("query parameter \"" + key + "\" given more than once");
  }
  const std::string text = req.get_param_value(key);
  const bool valid_chars = std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (text.empty() || text.size() > kMaxGroundName || !valid_chars) {
    const std::string shown = text.size() > 80 ? text.substr(0, 80) + "..." : text;
    return Status::invalid_argument(key + ": must be a ground name ([A-Za-z0-9_-], 1 to " +
                                    std::to_string(kMaxGroundName) + " characters), got \"" + shown + "\"");
  }
  return text;
}

// Per request, so without the checks at open: the coordinator serving
// this dashboard verified the file when it opened it (Store::Check), and
// a whole-file check on every request would cost a read of the file each.
Result<std::unique_ptr<Store>> open_store(const std::string& path) {
  return Store::open(path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust);
}

// Runs `body` and turns an escaped exception into a 500 JSON error (the
// server must keep serving whatever a handler meets).
template <typename Body>
void guarded(httplib::Response& res, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    send_error(res, 500, std::string("internal error: ") + e.what());
  }
}

using Sources = std::shared_ptr<const DashboardSources>;

void add_page_routes(httplib::Server& server) {
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    const auto page = web::asset("dashboard.html");
    if (!page) return send_error(res, 500, "dashboard.html is not built in");
    res.set_header("Cache-Control", "no-store");
    res.set_content(std::string(*page), "text/html; charset=utf-8");
  });
  server.Get(R"(/assets/([A-Za-z0-9_.\-]+))", [](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    const auto bytes = web::asset(name);
    if (!bytes) return send_error(res, 404, "no asset \"" + name + "\"");
    res.set_content(std::string(*bytes), std::string(content_type(name)));
  });
}

// A document of every experiment or of ?experiment=ID, whose "workers"
// are the live ones when the server has them (/api/status, /api/groups).
using ExperimentsDocument = Result<nlohmann::json> (*)(const Store&, std::optional<std::int64_t>);

httplib::Server::Handler experiments_route(const Sources& sources, ExperimentsDocument document) {
  return [sources, document](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      std::optional<std::int64_t> experiment;
      if (req.has_param("experiment")) {
        auto id = id_param(req, "experiment");
        if (!id.ok()) return send_error(res, 400, id.status().message());
        experiment = *id;
      }
      auto store = open_store(sources->db_path);
      if (!store.ok()) return send_error(res, 500, store.status().message());
      auto j = document(**store, experiment);
      if (!j.ok()) return send_error(res, http_status(j.status()), j.status().message());
      if (sources->live_workers) (*j)["workers"] = sources->live_workers();
      if (sources->live_rejections) (*j)["rejected"] = sources->live_rejections();
      send_json(res, 200, *j);
    });
  };
}

// A document of one ground name, ?experiment=ID&name=NAME (/api/group,
// /api/group-curve).
using GroupDocument = Result<nlohmann::json> (*)(const Store&, std::int64_t, const std::string&);

httplib::Server::Handler group_route(const Sources& sources, GroupDocument document) {
  return [sources, document](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      auto experiment = id_param(req, "experiment");
      if (!experiment.ok()) return send_error(res, 400, experiment.status().message());
      auto name = name_param(req, "name");
      if (!name.ok()) return send_error(res, 400, name.status().message());
      auto store = open_store(sources->db_path);
      if (!store.ok()) return send_error(res, 500, store.status().message());
      auto j = document(**store, *experiment, *name);
      if (!j.ok()) return send_error(res, http_status(j.status()), j.status().message());
      send_json(res, 200, *j);
    });
  };
}

void add_api_routes(httplib::Server& server, const Sources& sources) {
  server.Get("/api/status", experiments_route(sources, &dashboard_status_json));
  server.Get("/api/groups", experiments_route(sources, &dashboard_groups_json));
  server.Get("/api/group", group_route(sources, &dashboard_group_json));
  server.Get("/api/group-curve", group_route(sources, &dashboard_group_curve_json));
  server.Get("/api/curve", [sources](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      auto id = id_param(req, "ground");
      if (!id.ok()) return send_error(res, 400, id.status().message());
      auto store = open_store(sources->db_path);
      if (!store.ok()) return send_error(res, 500, store.status().message());
      auto j = dashboard_curve_json(**store, *id);
      if (!j.ok()) return send_error(res, http_status(j.status()), j.status().message());
      send_json(res, 200, *j);
    });
  });
  server.Get("/api/replay", [sources](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      auto id = id_param(req, "individual");
      if (!id.ok()) return send_error(res, 400, id.status().message());
      if (!sources->replay_json) return send_error(res, 404, "replays are not available from this server");
      auto text = sources->replay_json(*id);
      if (!text.ok()) return send_error(res, http_status(text.status()), text.status().message());
      res.set_header("Cache-Control", "no-store");
      res.set_content(std::move(text).value(), "application/json");
    });
  });
}

// Other methods are refused; unrouted paths and httplib's own errors
// (malformed requests) get a JSON body too.
void add_error_routes(httplib::Server& server) {
  auto not_allowed = [](const httplib::Request& req, httplib::Response& res) {
    send_error(res, 405, "method " + req.method + " not allowed (the dashboard is read-only)");
  };
  server.Post(".*", not_allowed);
  server.Put(".*", not_allowed);
  server.Delete(".*", not_allowed);
  server.Patch(".*", not_allowed);
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string what = res.status == 404 ? "no such path: " + req.path : "bad request";
    res.set_content(dump({{"error", what}}), "application/json");
  });
}

void add_routes(httplib::Server& server, const Sources& sources) {
  add_page_routes(server);
  add_api_routes(server, sources);
  add_error_routes(server);
}

}  // namespace

Dashboard::Dashboard(std::unique_ptr<httplib::Server> server, std::string host, int port)
    : server_(std::move(server)), host_(std::move(host)), port_(port) {}

Result<std::unique_ptr<Dashboard>> Dashboard::start(const std::string& host, int port, DashboardSources sources) {
  if (sources.db_path.empty()) return Status::invalid_argument("dashboard: no database path");
  if (port < 0 || port > 65535) {
    return Status::invalid_argument("dashboard: port must be in [0, 65535], got " + std::to_string(port));
  }
  auto server = std::make_unique<httplib::Server>();
  server->new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  server->set_payload_max_length(kMaxPayload);
  server->set_keep_alive_max_count(100);
  server->set_keep_alive_timeout(kKeepAliveIdleSeconds);
  // httplib's default is SO_REUSEPORT, which lets a second server share a
  // port that is in use; SO_REUSEADDR only allows rebinding a port whose
  // old connections are in TIME_WAIT (a restarted coordinator).
  server->set_socket_options([](int sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  add_routes(*server, std::make_shared<const DashboardSources>(std::move(sources)));

  int bound = port;
  if (port == 0) {
    bound = server->bind_to_any_port(host);
    if (bound <= 0) return Status::io_error("dashboard: cannot bind " + host + " to any port");
  } else if (!server->bind_to_port(host, port)) {
    return Status::io_error("dashboard: cannot bind " + host + ":" + std::to_string(port) +
                            " (in use, or not an address of this machine)");
  }
  std::unique_ptr<Dashboard> d(new Dashboard(std::move(server), host, bound));
  httplib::Server* raw = d->server_.get();
  d->thread_ = std::thread([raw] { raw->listen_after_bind(); });
  // stop() only takes effect once the listening loop runs: wait for it, so
  // that a Dashboard destroyed right away still stops.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!raw->is_running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!raw->is_running()) return Status::internal("dashboard: the server thread did not start");
  return d;
}

Dashboard::~Dashboard() {
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace mg::coordinator
