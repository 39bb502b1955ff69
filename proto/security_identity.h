// A DDS Security identity directory (docs/security.md), as
// deploy/security/morphogrid-pki.sh writes it: the files one participant
// needs to authenticate and to prove what it may publish and read.
//
//   identity_ca.pem     the cluster CA that signs identities
//   identity.pem        this identity's certificate (subject CN=NAME,OU=ROLE,O=...)
//   identity_key.pem    its private key (EC P-256 or RSA, unencrypted)
//   permissions_ca.pem  the CA that signs governance and permissions
//   governance.p7s      the cluster's signed governance
//   permissions.p7s     this identity's signed permissions
//
// Every DDS command takes one as --security DIR (or MORPHOGRID_SECURITY).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "proto/status.h"

namespace mg::proto {

inline constexpr std::array<std::string_view, 6> kSecurityFiles = {
    "identity_ca.pem", "identity.pem", "identity_key.pem", "permissions_ca.pem", "governance.p7s", "permissions.p7s"};

// The absolute path of `dir` when it holds every file of kSecurityFiles as
// a readable regular file; else kInvalidArgument naming the first missing
// or unreadable one ("identity.pem (/etc/mg/id/identity.pem): No such file
// or directory").
Result<std::string> check_security_dir(std::string_view dir);

}  // namespace mg::proto
