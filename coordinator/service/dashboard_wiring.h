// The dashboard as the CLI starts it (`morphogrid coordinator --http` and
// `morphogrid run --http`): parses ADDR:PORT, starts a
// coordinator::Dashboard (coordinator/dashboard/dashboard.h) on the
// database and prints its URL on standard error.
//
// The replay panel's trajectories come from cli::replay_trajectory_json
// (cli/replay.h) with default options, on a read-only Store opened per
// request.
//
// addr_port: "HOST:PORT" with HOST an IPv4 address or "localhost" and PORT
// in [0, 65535] (0: any free port; see Dashboard::port()). Only loopback
// addresses (127.0.0.0/8, localhost) are accepted: anything else is
// kInvalidArgument naming the flag, because the dashboard has no
// authentication (docs/cli.md "Dashboard").
//
// live_workers: a snapshot of the workers the coordinator sees now, used
// for /api/status's "workers" instead of the store's table; may be empty
// (no function), then the store's `workers` rows are shown.
//
// Errors: kInvalidArgument for a malformed or non-loopback address;
// kIoError when the port cannot be bound.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "coordinator/dashboard/dashboard.h"
#include "proto/status.h"

namespace mg::cli {

Result<std::unique_ptr<coordinator::Dashboard>> start_dashboard(const std::string& addr_port,
                                                                const std::string& db_path,
                                                                std::function<nlohmann::json()> live_workers);

}  // namespace mg::cli
