#include "proto/idl/dds_security.h"

#include <cctype>
#include <cstdio>
#include <mutex>
#include <set>
#include <utility>

#include <dds/security/dds_security_api_defs.h>


#ifndef MG_DDS_SECURITY_PLUGIN_DIR
#error "MG_DDS_SECURITY_PLUGIN_DIR: the directory of Cyclone's libdds_security_*.so (proto/idl/CMakeLists.txt)"
#endif

namespace mg::proto::dds {

namespace {

// What Cyclone 0.10.2 logs when it refuses a remote participant or endpoint.
// Each pattern is followed by the refused entity's GUID (four hex words,
// "1101fca:dfb659f5:891a56bb:3c2"), whose first three are its participant.
constexpr std::string_view kUnauthenticatedWriter = "Non secure remote writer ";
constexpr std::string_view kUnauthenticatedReader = "Non secure remote reader ";
constexpr std::string_view kAccessDeniedWriter = "Access control does not allow remote writer ";
constexpr std::string_view kAccessDeniedReader = "Access control does not allow remote reader ";
constexpr std::string_view kSecureNotAllowed = "Remote secure participant ";
// Handshake failures (ddsi_handshake.c), one per failed step.
constexpr std::string_view kHandshakeFailures[] = {
    "Validate remote identity failed", "Begin handshake reply failed", "Begin handshake request failed",
    "Process handshake failed", "validate remote identity failed"};

struct Counters {
  std::mutex mu;
  std::set<std::string> unauthenticated;  // participant GUID prefixes
  std::set<std::string> denied;           // endpoint GUIDs
  std::uint64_t authentication_failed = 0;
  std::string last_error;                 // the latest error-level line, for create_participant
};

Counters& counters() {
  static Counters c;
  return c;
}

// The GUID at the start of `rest` ("a:b:c:d"), or empty.
std::string_view guid_at(std::string_view rest) {
  std::size_t n = 0;
  while (n < rest.size() && (std::isxdigit(static_cast<unsigned char>(rest[n])) != 0 || rest[n] == ':')) ++n;
  return rest.substr(0, n);
}

std::string_view participant_of(std::string_view guid) {
  const std::size_t last = guid.rfind(':');
  return last == std::string_view::npos ? guid : guid.substr(0, last);
}

// The GUID after `pattern` in `line`, or nullopt-as-empty when absent.
std::string_view guid_after(std::string_view line, std::string_view pattern) {
  const std::size_t at = line.find(pattern);
  if (at == std::string_view::npos) return {};
  return guid_at(line.substr(at + pattern.size()));
}

void log_sink(void* /*arg*/, const dds_log_data_t* data) {
  const std::string_view line(data->message, data->size);
  count_security_log_line(line);
  if ((data->priority & (DDS_LC_ERROR | DDS_LC_FATAL)) != 0) {
    Counters& c = counters();
    std::lock_guard<std::mutex> lock(c.mu);
    // Without Cyclone's header ("<time> [<domain>] <thread>: ").
    const std::size_t bracket = line.find("] ");
    const std::size_t colon = bracket == std::string_view::npos ? bracket : line.find(": ", bracket);
    const std::string_view text = colon == std::string_view::npos ? line : line.substr(colon + 2);
    if (!c.last_error.empty()) c.last_error += "; ";
    c.last_error.append(text);
  }
  // What Cyclone's default sink does: the line, on stderr.
  std::fwrite(data->message, 1, data->size, stderr);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void install_log_sink() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(log_sink, nullptr); });
}

std::string take_last_error() {
  Counters& c = counters();
  std::lock_guard<std::mutex> lock(c.mu);
  return std::exchange(c.last_error, std::string());
}

void set_security_properties(dds_qos_t* qos, const std::string& dir) {
  const std::string plugins = MG_DDS_SECURITY_PLUGIN_DIR;
  const std::pair<const char*, std::string> props[] = {
      {DDS_SEC_PROP_AUTH_LIBRARY_PATH, plugins + "/libdds_security_auth.so"},
      {DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication"},
      {DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, plugins + "/libdds_security_crypto.so"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_PATH, plugins + "/libdds_security_ac.so"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control"},
      {DDS_SEC_PROP_AUTH_IDENTITY_CA, "file:" + dir + "/identity_ca.pem"},
      {DDS_SEC_PROP_AUTH_IDENTITY_CERT, "file:" + dir + "/identity.pem"},
      {DDS_SEC_PROP_AUTH_PRIV_KEY, "file:" + dir + "/identity_key.pem"},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, "file:" + dir + "/permissions_ca.pem"},
      {DDS_SEC_PROP_ACCESS_GOVERNANCE, "file:" + dir + "/governance.p7s"},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS, "file:" + dir + "/permissions.p7s"},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
}

}  // namespace

void count_security_log_line(std::string_view line) {
  Counters& c = counters();
  std::lock_guard<std::mutex> lock(c.mu);
  for (std::string_view p : {kUnauthenticatedWriter, kUnauthenticatedReader}) {
    if (std::string_view g = guid_after(line, p); !g.empty()) c.unauthenticated.emplace(participant_of(g));
  }
  for (std::string_view p : {kAccessDeniedWriter, kAccessDeniedReader}) {
    if (std::string_view g = guid_after(line, p); !g.empty()) c.denied.emplace(g);
  }
  if (std::string_view g = guid_after(line, kSecureNotAllowed); !g.empty()) ++c.authentication_failed;
  for (std::string_view p : kHandshakeFailures) {
    if (line.find(p) != std::string_view::npos) ++c.authentication_failed;
  }
}

SecurityRefusals security_refusals() {
  Counters& c = counters();
  std::lock_guard<std::mutex> lock(c.mu);
  return {c.unauthenticated.size(), c.authentication_failed, c.denied.size()};
}

Result<Entity> create_participant(dds_domainid_t domain, const std::string& security_dir) {
  if (security_dir.empty()) return make_entity(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
  install_log_sink();
  Qos qos;
  set_security_properties(qos.get(), security_dir);
  (void)take_last_error();
  const dds_entity_t pp = dds_create_participant(domain, qos.get(), nullptr);
  if (pp >= 0) return Entity(pp);
  const std::string why = take_last_error();
  return Status::internal("dds_create_participant with the identity in " + security_dir + ": " +
                          dds_strretcode(pp) + (why.empty() ? "" : " (" + why + ")"));
}

}  // namespace mg::proto::dds
