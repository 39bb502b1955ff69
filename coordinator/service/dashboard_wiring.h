// The dashboard of a coordinator process (`morphogrid coordinator --http`
// and `morphogrid run --http`): parses ADDR:PORT, starts a Dashboard
// (coordinator/dashboard/dashboard.h) on the database and prints its URL
// on standard error.
//
// replay: the replay panel's trajectory JSON of an individual, given a
// read-only Store opened per request (the caller wires re-simulation in,
// which the coordinator cannot do itself); may be empty (no function),
// then the panel's requests get 404.
//
// addr_port: "HOST:PORT" with HOST an IPv4 address or "localhost" and PORT
// in [0, 65535] (0: any free port; see Dashboard::port()). Only loopback
// addresses (127.0.0.0/8, localhost) are accepted: anything else is
// kInvalidArgument naming the flag, because the dashboard has no
// authentication (docs/cli.md "Dashboard").
//
// live: what the coordinator knows that the store does not
// (LiveSources); each function may be empty.
//
// Errors: kInvalidArgument for a malformed or non-loopback address;
// kIoError when the port cannot be bound.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "coordinator/dashboard/dashboard.h"
#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::coordinator {

// The trajectory JSON of an individual of `store` (errors as the replay's).
using ReplayJsonFunction = std::function<Result<std::string>(const Store& store, std::int64_t individual_id)>;

// What a coordinator serves live: the workers its scheduler sees now
// (/api/status "workers" instead of the store's rows; without it the rows
// are shown), and the messages it refused (/api/status "rejected";
// without it the key is absent).
struct LiveSources {
  std::function<nlohmann::json()> workers;
  std::function<nlohmann::json()> rejections;
};

Result<std::unique_ptr<Dashboard>> start_dashboard(const std::string& addr_port, const std::string& db_path,
                                                   LiveSources live, ReplayJsonFunction replay);

}  // namespace mg::coordinator
