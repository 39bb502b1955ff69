// DDS participants with or without DDS Security (docs/security.md), and
// what Cyclone refused on this process's behalf.
//
// Security is configured on the participant's QoS (the dds.sec.*
// properties: Cyclone's builtin authentication, access control and
// cryptography plugins, and the files of an identity directory), so every
// process picks its own identity whatever CYCLONEDDS_URI says, and a
// configuration file needs no <Security> section.
//
// Errors: Cyclone says why it refuses a secured participant (an expired
// certificate, permissions the CA did not sign) only in its log. A process
// that creates one installs a log sink that passes every line on to stderr
// unchanged, as Cyclone's own sink does, and keeps the error lines logged
// while the participant was being created, for the returned Status.
//
// What DDS Security refuses later (remote participants without an
// identity) is counted by coordinator/transport/dds_participant_watch.h.
//
// Thread rules: any thread; the sink runs on Cyclone's threads and keeps
// its state under a mutex.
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

}  // namespace mg::proto::dds
