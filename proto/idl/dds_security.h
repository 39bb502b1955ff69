// DDS participants with or without DDS Security (docs/security.md), and
// what Cyclone refused on this process's behalf.
//
// Security is configured on the participant's QoS (the dds.sec.*
// properties: Cyclone's builtin authentication, access control and
// cryptography plugins, and the files of an identity directory), so every
// process picks its own identity whatever CYCLONEDDS_URI says, and a
// configuration file needs no <Security> section.
//
// Refusals: Cyclone 0.10 reports a participant or endpoint it refuses only
// in its log (a warning per refused remote endpoint, one per failed
// handshake step). A process that creates a secured participant installs a
// log sink that passes every line on to stderr unchanged and counts those
// reports (security_refusals()); the texts are Cyclone 0.10.2's
// (ddsi_security_omg.c, ddsi_handshake.c), kept in one table in the .cc.
//
// Thread rules: any thread; the counters are updated from Cyclone's
// threads under a mutex.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <dds/dds.h>

#include "proto/idl/dds_handle.h"
#include "proto/status.h"

namespace mg::proto::dds {

// A participant on `domain` (DDS_DOMAIN_DEFAULT for the configuration's).
// `security_dir`: empty for none, else a directory that
// proto::check_security_dir accepted. A secured participant that Cyclone
// refuses to create (an expired certificate, permissions not signed by the
// permissions CA, a subject that does not match) fails with Cyclone's own
// reason, which it logged, in the message.
Result<Entity> create_participant(dds_domainid_t domain, const std::string& security_dir);

struct SecurityRefusals {
  // Remote participants without an identity (DDS Security off): distinct
  // participants whose endpoints were refused.
  std::uint64_t unauthenticated = 0;
  // Handshake steps that failed: a certificate not from this cluster's CA,
  // expired or revoked, a forged token.
  std::uint64_t authentication_failed = 0;
  // Remote endpoints of authenticated participants that their permissions
  // do not allow (a worker identity writing submissions).
  std::uint64_t access_denied = 0;
};

// Since the process started; all zero when no secured participant was made.
SecurityRefusals security_refusals();

// One Cyclone log line as the sink sees it, for tests: counts it as
// security_refusals() does.
void count_security_log_line(std::string_view line);

}  // namespace mg::proto::dds
