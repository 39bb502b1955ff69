#include "proto/idl/dds_security.h"

#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include <dds/security/dds_security_api_defs.h>

#ifndef MG_DDS_SECURITY_PLUGIN_DIR
#error "MG_DDS_SECURITY_PLUGIN_DIR: the directory of Cyclone's libdds_security_*.so (proto/idl/CMakeLists.txt)"
#endif

namespace mg::proto::dds {

namespace {

// The error lines logged since the last take_last_error(), at most
// kMaxErrorText characters (a process that logs errors for days keeps no more).
constexpr std::size_t kMaxErrorText = 2000;
struct SinkState {
  std::mutex mu;
  std::string last_error;
};

SinkState& sink_state() {
  static SinkState c;
  return c;
}

void log_sink(void* /*arg*/, const dds_log_data_t* data) {
  const std::string_view line(data->message, data->size);
  if ((data->priority & (DDS_LC_ERROR | DDS_LC_FATAL)) != 0) {
    SinkState& c = sink_state();
    std::lock_guard<std::mutex> lock(c.mu);
    // Without Cyclone's header ("<time> [<domain>] <thread>: ").
    const std::size_t bracket = line.find("] ");
    const std::size_t colon = bracket == std::string_view::npos ? bracket : line.find(": ", bracket);
    const std::string_view text = colon == std::string_view::npos ? line : line.substr(colon + 2);
    if (c.last_error.size() < kMaxErrorText) {
      if (!c.last_error.empty()) c.last_error += "; ";
      c.last_error.append(text.substr(0, kMaxErrorText - c.last_error.size()));
    }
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
  SinkState& c = sink_state();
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
