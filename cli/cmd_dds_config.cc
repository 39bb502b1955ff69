// `morphogrid dds-config (--peers HOST... | --multicast) [--interface IF]
//  [--participants-per-host N] [--lease S] [--mtu BYTES] [--domain ID]
//  [--out FILE]`: writes a Cyclone DDS configuration for a real network
// (cli/dds_config.h; docs/deploy.md "1. DDS on a real network"), to FILE
// or standard output. Every morphogrid process reads it through
// CYCLONEDDS_URI=file://FILE.
//
// Exit: 0 written; 1 FILE could not be written; 2 bad command line.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/dds_config.h"
#include "cli/io.h"

namespace mg::cli {
namespace {

struct DdsConfigCommand {
  ClusterDdsOptions options;
  std::vector<std::string> peers;  // as given: split at commas and white space
  std::string out;
};

int run_dds_config(DdsConfigCommand& c) {
  c.options.peers = split_host_list(c.peers);
  auto xml = render_cluster_dds(c.options);
  if (!xml.ok()) {
    std::cerr << "morphogrid " << xml.status().message() << "\n";
    return kExitBadInput;
  }
  if (c.out.empty()) {
    std::cout << *xml;
    return kExitOk;
  }
  if (Status s = replace_text_file(c.out, *xml); !s.is_ok()) {
    print_error("dds-config", s.message());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void add_dds_config_command(CLI::App& app, CommandList& commands) {
  auto c = std::make_shared<DdsConfigCommand>();
  CLI::App* sub = app.add_subcommand("dds-config", "Write a Cyclone DDS configuration for a cluster's network");
  sub->add_option("--peers", c->peers,
                  "Hosts to discover by unicast (names or addresses; commas or spaces also separate)");
  sub->add_flag("--multicast", c->options.multicast, "Discover and send by multicast on the interface");
  sub->add_option("--interface", c->options.interface, "Network interface, by name (eth0) or address (default: Cyclone's choice)");
  sub->add_option("--participants-per-host", c->options.participants_per_host,
                  "DDS participants one host runs at once (1 per worker, 2 for the coordinator, 1 per status/watch/submit)")
      ->capture_default_str();
  sub->add_option("--lease", c->options.lease_s, "Seconds of silence after which a participant is gone")
      ->capture_default_str();
  sub->add_option("--mtu", c->options.mtu, "The network's MTU in bytes (no datagram is larger)")->capture_default_str();
  sub->add_option("--domain", c->options.domain, "DDS domain id the listed ports are for")->capture_default_str();
  sub->add_option("--out", c->out, "Write to this file (default: standard output)");
  commands.push_back({sub, [c]() { return run_dds_config(*c); }});
}

}  // namespace mg::cli
