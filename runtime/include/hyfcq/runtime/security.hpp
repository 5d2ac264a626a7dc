#pragma once
/// @file DDS-Security keystores (sros2-like, simpler): identity CA, permissions CA, a signed
/// governance document, and per-process enclaves (key, certificate, signed permissions).
/// Uses the Debian `openssl` tool (run with an argv vector, no shell); no DDS headers.
///
/// Layout:
///   KEYSTORE/public/{identity_ca.cert.pem, permissions_ca.cert.pem, governance.xml, governance.p7s}
///   KEYSTORE/private/{identity_ca.key.pem, permissions_ca.key.pem, ca/}     (0700 / 0600)
///   KEYSTORE/enclaves/NAME/{cert.pem, key.pem, permissions.xml, permissions.p7s,
///                           governance.p7s, identity_ca.cert.pem, permissions_ca.cert.pem}
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hyfcq::runtime {
class Participant;
}  // namespace hyfcq::runtime

namespace hyfcq::runtime::security {

/// Environment fallback of the participant (see SecurityConfig in participant.hpp).
constexpr const char* kKeystoreEnv = "HYFCQ_SECURITY_KEYSTORE";
constexpr const char* kEnclaveEnv = "HYFCQ_SECURITY_ENCLAVE";

/// A keystore or enclave operation failed (message names the file and the reason).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Status {
  kOk,
  kMissing,        ///< a file does not exist
  kUnreadable,     ///< exists but cannot be read
  kBadSignature,   ///< not signed by the expected CA, or modified after signing
  kExpired,        ///< certificate or permissions validity ended
  kNotYetValid,    ///< validity starts in the future
  kMismatch,       ///< key does not belong to the certificate, subject differs, ...
  kInvalid,        ///< malformed content
  kToolFailed,     ///< openssl missing or failed unexpectedly
};
const char* to_string(Status status);

/// Outcome of a check: the first problem found (file + reason), or kOk.
struct CheckResult {
  Status status{Status::kOk};
  std::string file;
  std::string reason;
  bool ok() const { return status == Status::kOk; }
  /// "FILE: REASON" (or "ok").
  std::string message() const;
};

/// Domain ids the governance and permissions cover.
struct DomainRange {
  int min{0};
  int max{230};
};

struct InitOptions {
  int ca_validity_days{3650};
  DomainRange domains;
};

/// Topics one enclave may publish / subscribe (exact DDS names, e.g. rt/hyfcq/goal; Fast DDS
/// also accepts fnmatch patterns).
struct TopicPermissions {
  std::set<std::string> publish;
  std::set<std::string> subscribe;
};

struct EnclaveOptions {
  int validity_days{365};
  /// Certificate (and permissions) validity starts this many days in the past; with
  /// validity_days < backdate_days the enclave is already expired (for tests).
  int backdate_days{0};
  DomainRange domains;
  TopicPermissions topics;
};

// ---------------------------------------------------------------- paths

std::string public_dir(const std::string& keystore);
std::string private_dir(const std::string& keystore);
std::string enclave_dir(const std::string& keystore, const std::string& enclave);
/// The files of an enclave, in check order.
std::vector<std::string> enclave_files(const std::string& keystore, const std::string& enclave);
/// Enclave names: letters, digits, '_', '-', '.' (they become a certificate CN).
bool valid_enclave_name(const std::string& name);

// ---------------------------------------------------------------- documents (pure)

/// Governance: unauthenticated participants refused, join access control, discovery and
/// liveliness ENCRYPT, RTPS SIGN, every topic access controlled, metadata and data ENCRYPT.
std::string governance_xml(const DomainRange& domains);
/// Permissions of one subject; `not_before` / `not_after` as "YYYY-MM-DDTHH:MM:SS" (UTC);
/// default DENY.
std::string permissions_xml(const std::string& subject, const std::string& not_before,
                            const std::string& not_after, const DomainRange& domains,
                            const TopicPermissions& topics);
/// Text between <tag> and </tag> of the first occurrence ("" if absent).
std::string xml_element(const std::string& xml, const std::string& tag);

// ---------------------------------------------------------------- keystore operations

/// Creates a keystore (CAs, governance). Refuses an existing keystore.
/// @throws SecurityError
void init_keystore(const std::string& keystore, const InitOptions& options = {});
/// Creates (or replaces) an enclave: key, certificate signed by the identity CA, permissions
/// signed by the permissions CA, copies of the CA certificates and the governance.
/// @throws SecurityError
void create_enclave(const std::string& keystore, const std::string& enclave,
                    const EnclaveOptions& options);
/// Verifies every file of an enclave: present and readable, certificate signed by the identity
/// CA and within its validity, key matching the certificate, permissions and governance signed
/// by the permissions CA, permissions subject = certificate subject, permissions in validity.
CheckResult check_enclave(const std::string& keystore, const std::string& enclave);
/// Enclave names found in the keystore (sorted).
std::vector<std::string> list_enclaves(const std::string& keystore);
/// Topics an enclave's signed permissions allow (parsed from permissions.xml).
TopicPermissions read_enclave_topics(const std::string& keystore, const std::string& enclave);

/// Fast DDS participant properties (dds.sec.*) enabling PKI-DH, Access-Permissions and
/// AES-GCM-GMAC with this enclave's files (absolute file:// URIs).
std::vector<std::pair<std::string, std::string>> participant_properties(
    const std::string& keystore, const std::string& enclave);

// ---------------------------------------------------------------- tools

struct ToolResult {
  int exit_code{-1};
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs argv[0] (searched in PATH) without a shell; `env_set` / `env_unset` adjust the child's
/// environment. @throws SecurityError if it cannot be started.
ToolResult run_tool(const std::vector<std::string>& argv,
                    const std::map<std::string, std::string>& env_set = {},
                    const std::vector<std::string>& env_unset = {});

/// True if the participant runs with DDS-Security access control.
bool access_control_enabled(Participant& participant);
/// "cannot create WHAT for topic 'T'", plus ": not permitted by the enclave's permissions (T)"
/// when access control is on (the usual reason then). Defined in participant.cpp.
std::string endpoint_error(Participant& participant, const std::string& what,
                           const std::string& topic);

}  // namespace hyfcq::runtime::security
