#include "coordinator/service/dashboard_wiring.h"

#include <arpa/inet.h>

#include <charconv>
#include <iostream>
#include <utility>


namespace mg::coordinator {
namespace {

struct HostPort {
  std::string host;
  int port = 0;
};

Result<HostPort> parse_addr_port(const std::string& text) {
  const std::string what = "--http: ";
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return Status::invalid_argument(what + "expected ADDR:PORT (e.g. 127.0.0.1:8080), got \"" + text + "\"");
  }
  HostPort hp;
  hp.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  const char* end = port.data() + port.size();
  const auto [ptr, ec] = std::from_chars(port.data(), end, hp.port);
  if (ec != std::errc() || ptr != end || hp.port < 0 || hp.port > 65535) {
    return Status::invalid_argument(what + "port must be an integer in [0, 65535], got \"" + port + "\"");
  }
  if (hp.host == "localhost") {
    hp.host = "127.0.0.1";
    return hp;
  }
  in_addr addr{};
  if (inet_pton(AF_INET, hp.host.c_str(), &addr) != 1) {
    return Status::invalid_argument(what + "address must be an IPv4 address or localhost, got \"" + hp.host + "\"");
  }
  if ((ntohl(addr.s_addr) >> 24) != 127) {
    return Status::invalid_argument(what + "the dashboard has no authentication and serves only loopback "
                                    "addresses (127.0.0.0/8), got \"" + hp.host +
                                    "\"; reach it from elsewhere through an SSH tunnel (docs/cli.md \"Dashboard\")");
  }
  return hp;
}

}  // namespace

Result<std::unique_ptr<Dashboard>> start_dashboard(const std::string& addr_port, const std::string& db_path,
                                                   LiveSources live, ReplayJsonFunction replay) {
  auto hp = parse_addr_port(addr_port);
  if (!hp.ok()) return hp.status();
  DashboardSources sources;
  sources.db_path = db_path;
  sources.live_workers = std::move(live.workers);
  sources.live_rejections = std::move(live.rejections);
  if (replay) {
    sources.replay_json = [db_path, replay = std::move(replay)](std::int64_t individual_id) -> Result<std::string> {
      // Per request: verified by the coordinator's own open (Store::Check).
      auto store = Store::open(db_path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust);
      if (!store.ok()) return store.status();
      return replay(**store, individual_id);
    };
  }
  auto dashboard = Dashboard::start(hp->host, hp->port, std::move(sources));
  if (!dashboard.ok()) return dashboard.status();
  std::cerr << "dashboard: http://" << (*dashboard)->host() << ":" << (*dashboard)->port() << "/" << std::endl;
  return dashboard;
}

}  // namespace mg::coordinator
