// `--security DIR` of every command that joins DDS (docs/security.md):
// an identity directory made by deploy/security/morphogrid-pki.sh; the
// environment variable MORPHOGRID_SECURITY gives the default, so a
// systemd unit or a batch script sets it once for every command.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "proto/status.h"

namespace mg::cli {

inline constexpr const char* kSecurityEnv = "MORPHOGRID_SECURITY";

// Adds --security to `sub`, stored in `dir`.
void add_security_option(CLI::App* sub, std::string& dir);

// "" when no identity was given; else the directory's absolute path once
// every file it needs is there (kInvalidArgument naming the missing one,
// prefixed with "--security").
Result<std::string> security_dir(const std::string& given);

// What morphogrid-pki.sh recorded next to the certificate: the identity's
// role ("worker", ...) and name, or "" when the file is absent.
std::string identity_role(const std::string& dir);
std::string identity_name(const std::string& dir);

}  // namespace mg::cli
