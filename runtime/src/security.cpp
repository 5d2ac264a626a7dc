#include "hyfcq/runtime/security.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace hyfcq::runtime::security {

namespace fs = std::filesystem;

namespace {
constexpr int64_t kSecondsPerDay = 86400;
/// Longest validity accepted for CAs and enclaves [days] (100 years).
constexpr int kMaxValidityDays = 36500;
constexpr const char* kIdentityCaCert = "identity_ca.cert.pem";
constexpr const char* kPermissionsCaCert = "permissions_ca.cert.pem";
constexpr const char* kIdentityCaKey = "identity_ca.key.pem";
constexpr const char* kPermissionsCaKey = "permissions_ca.key.pem";

std::string join(const std::string& a, const std::string& b) { return (fs::path(a) / b).string(); }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path + ": cannot be read: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text, mode_t mode = 0644) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw SecurityError(path + ": cannot be written: " + std::strerror(errno));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw SecurityError(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  ::chmod(path.c_str(), mode);
}

/// An empty file with mode 0600 that openssl then writes into (so a key is never readable
/// by others, not even for a moment).
void create_private_file(const std::string& path) { write_text(path, "", 0600); }

void make_dir(const std::string& path, mode_t mode) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw SecurityError(path + ": cannot create directory: " + ec.message());
  ::chmod(path.c_str(), mode);
}

/// Runs openssl; throws with its stderr when it fails.
std::string openssl(const std::vector<std::string>& args, const std::string& what) {
  std::vector<std::string> argv{"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ToolResult r = run_tool(argv);
  if (r.exit_code != 0) {
    std::string err = r.err.empty() ? r.out : r.err;
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw SecurityError(what + ": openssl " + args.front() + " failed (exit " +
                        std::to_string(r.exit_code) + "): " + err);
  }
  return r.out;
}

std::string first_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("error") != std::string::npos) return line;
    if (!line.empty()) last = line;
  }
  return last;
}

std::string utc_text(int64_t t, bool xml) {
  const std::time_t tt = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), xml ? "%Y-%m-%dT%H:%M:%S" : "%Y%m%d%H%M%SZ", &tm);
  return buf;
}

std::string escape_xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string domains_xml(const DomainRange& d, const std::string& indent) {
  std::ostringstream x;
  x << indent << "<domains>\n"
    << indent << "  <id_range><min>" << d.min << "</min><max>" << d.max << "</max></id_range>\n"
    << indent << "</domains>\n";
  return x.str();
}

std::string ca_config(const std::string& keystore) {
  const std::string dir = fs::absolute(join(private_dir(keystore), "ca")).string();
  std::ostringstream c;
  c << "# openssl ca configuration of this keystore (hyfcq security enclave)\n"
    << "[ ca ]\ndefault_ca = hyfcq_identity_ca\n"
    << "[ hyfcq_identity_ca ]\n"
    << "database = " << dir << "/index.txt\n"
    << "new_certs_dir = " << dir << "\n"
    << "serial = " << dir << "/serial\n"
    << "default_md = sha256\npolicy = hyfcq_policy\nunique_subject = no\nemail_in_dn = no\n"
    << "copy_extensions = none\nx509_extensions = hyfcq_enclave_ext\n"
    << "[ hyfcq_policy ]\ncommonName = supplied\n"
    << "[ hyfcq_enclave_ext ]\nbasicConstraints = critical, CA:FALSE\n"
    << "subjectKeyIdentifier = hash\nauthorityKeyIdentifier = keyid\n";
  return c.str();
}

void make_ca(const std::string& key, const std::string& cert, const std::string& cn, int days) {
  create_private_file(key);
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key}, key);
  openssl({"req", "-x509", "-new", "-key", key, "-sha256", "-days", std::to_string(days), "-subj",
           "/CN=" + cn, "-out", cert},
          cert);
}

void sign_document(const std::string& in, const std::string& out, const std::string& ca_cert,
                   const std::string& ca_key) {
  openssl({"smime", "-sign", "-in", in, "-text", "-out", out, "-signer", ca_cert, "-inkey", ca_key,
           "-md", "sha256"},
          out);
}

/// `text` without carriage returns (S/MIME text content comes back with CRLF line ends).
std::string without_cr(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

CheckResult problem(Status s, const std::string& file, const std::string& reason) {
  return CheckResult{s, file, reason};
}

/// Verifies an S/MIME signed document against `ca`; returns the signed content.
CheckResult verify_signed(const std::string& file, const std::string& ca, std::string* content) {
  const ToolResult r = run_tool({"openssl", "smime", "-verify", "-in", file, "-CAfile", ca, "-text"});
  if (r.exit_code != 0) {
    return problem(Status::kBadSignature, file,
                   "bad signature: not signed by the permissions CA (" + ca +
                       ") or modified after signing (openssl: " + first_line(r.err + r.out) + ")");
  }
  *content = r.out;
  return {};
}

std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  size_t pos = 0;
  for (;;) {
    const size_t a = xml.find(open, pos);
    if (a == std::string::npos) break;
    const size_t b = xml.find(close, a + open.size());
    if (b == std::string::npos) break;
    out.push_back(xml.substr(a + open.size(), b - a - open.size()));
    pos = b + close.size();
  }
  return out;
}
}  // namespace

const char* to_string(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kMissing: return "missing";
    case Status::kUnreadable: return "unreadable";
    case Status::kBadSignature: return "bad signature";
    case Status::kExpired: return "expired";
    case Status::kNotYetValid: return "not yet valid";
    case Status::kMismatch: return "mismatch";
    case Status::kInvalid: return "invalid";
    case Status::kToolFailed: return "tool failed";
  }
  return "?";
}

std::string CheckResult::message() const { return ok() ? "ok" : file + ": " + reason; }

// ---------------------------------------------------------------- paths

std::string public_dir(const std::string& keystore) { return join(keystore, "public"); }
std::string private_dir(const std::string& keystore) { return join(keystore, "private"); }
std::string enclave_dir(const std::string& keystore, const std::string& enclave) {
  return join(join(keystore, "enclaves"), enclave);
}

std::vector<std::string> enclave_files(const std::string& keystore, const std::string& enclave) {
  const std::string d = enclave_dir(keystore, enclave);
  return {join(d, kIdentityCaCert), join(d, kPermissionsCaCert), join(d, "cert.pem"),
          join(d, "key.pem"),       join(d, "governance.p7s"),    join(d, "permissions.p7s")};
}

bool valid_enclave_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// ---------------------------------------------------------------- documents

std::string governance_xml(const DomainRange& domains) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
       "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n    <domain_rule>\n"
    << domains_xml(domains, "      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n      </topic_access_rules>\n"
    << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return x.str();
}

std::string permissions_xml(const std::string& subject, const std::string& not_before,
                            const std::string& not_after, const DomainRange& domains,
                            const TopicPermissions& topics) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
       "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n    <grant name=\"" << escape_xml(subject) << "\">\n"
    << "      <subject_name>" << escape_xml(subject) << "</subject_name>\n"
    << "      <validity>\n        <not_before>" << not_before << "</not_before>\n"
    << "        <not_after>" << not_after << "</not_after>\n      </validity>\n";
  if (!topics.publish.empty() || !topics.subscribe.empty()) {
    x << "      <allow_rule>\n" << domains_xml(domains, "        ");
    const auto list = [&x](const char* kind, const std::set<std::string>& names) {
      if (names.empty()) return;
      x << "        <" << kind << ">\n          <topics>\n";
      for (const auto& t : names) x << "            <topic>" << escape_xml(t) << "</topic>\n";
      x << "          </topics>\n        </" << kind << ">\n";
    };
    list("publish", topics.publish);
    list("subscribe", topics.subscribe);
    x << "      </allow_rule>\n";
  }
  x << "      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return x.str();
}

std::string xml_element(const std::string& xml, const std::string& tag) {
  const auto all = elements(xml, tag);
  return all.empty() ? std::string() : all.front();
}

// ---------------------------------------------------------------- keystore operations

void init_keystore(const std::string& keystore, const InitOptions& options) {
  const std::string pub = public_dir(keystore), priv = private_dir(keystore);
  if (fs::exists(join(pub, kIdentityCaCert)) || fs::exists(join(priv, kIdentityCaKey))) {
    throw SecurityError(keystore + ": already a keystore (remove it first to start over)");
  }
  // Everything is checked before anything is made, and the keystore is built in a staging
  // directory renamed into place at the end: a failure leaves nothing behind to refuse a retry.
  if (options.domains.min < 0 || options.domains.max > 232 || options.domains.min > options.domains.max) {
    throw SecurityError("domain range " + std::to_string(options.domains.min) + "-" +
                        std::to_string(options.domains.max) + " is not within 0-232");
  }
  if (options.ca_validity_days < 1 || options.ca_validity_days > kMaxValidityDays) {
    throw SecurityError("CA validity = " + std::to_string(options.ca_validity_days) + " days is outside [1, " +
                        std::to_string(kMaxValidityDays) + "] days");
  }
  std::error_code ec;
  if (fs::exists(keystore, ec) && !(fs::is_directory(keystore, ec) && fs::is_empty(keystore, ec))) {
    throw SecurityError(keystore + ": exists and is not an empty directory (not a keystore: remove it or choose another)");
  }
  const std::string staging = fs::path(keystore).lexically_normal().string() + ".partial";
  fs::remove_all(staging, ec);
  const std::string spub = public_dir(staging), spriv = private_dir(staging);
  try {
    make_dir(staging, 0755);
    make_dir(spub, 0755);
    make_dir(spriv, 0700);
    make_dir(join(spriv, "ca"), 0700);
    make_dir(join(staging, "enclaves"), 0755);
    make_ca(join(spriv, kIdentityCaKey), join(spub, kIdentityCaCert), "hyfcq identity CA",
            options.ca_validity_days);
    make_ca(join(spriv, kPermissionsCaKey), join(spub, kPermissionsCaCert), "hyfcq permissions CA",
            options.ca_validity_days);
    write_text(join(spub, "governance.xml"), governance_xml(options.domains));
    sign_document(join(spub, "governance.xml"), join(spub, "governance.p7s"),
                  join(spub, kPermissionsCaCert), join(spriv, kPermissionsCaKey));
    // The CA configuration names the final paths.
    write_text(join(join(spriv, "ca"), "ca.cnf"), ca_config(keystore), 0600);
    write_text(join(join(spriv, "ca"), "index.txt"), "", 0600);
    write_text(join(join(spriv, "ca"), "serial"), "1000\n", 0600);
    if (fs::exists(keystore, ec)) fs::remove(keystore, ec);  // the empty directory
    fs::rename(staging, keystore, ec);
    if (ec) throw SecurityError(keystore + ": cannot create: " + ec.message());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

void create_enclave(const std::string& keystore, const std::string& enclave,
                    const EnclaveOptions& options) {
  if (!valid_enclave_name(enclave)) {
    throw SecurityError("enclave name '" + enclave +
                        "' must be 1-64 letters, digits, '_', '-' or '.' (not starting with '.')");
  }
  if (options.validity_days < 0 || options.backdate_days < 0 || options.validity_days > kMaxValidityDays ||
      options.backdate_days > kMaxValidityDays) {
    throw SecurityError("validity and backdate days must be in [0, " + std::to_string(kMaxValidityDays) + "]");
  }
  const std::string pub = public_dir(keystore), priv = private_dir(keystore);
  for (const std::string& f : {join(pub, kIdentityCaCert), join(pub, kPermissionsCaCert),
                               join(pub, "governance.p7s"), join(priv, kIdentityCaKey),
                               join(priv, kPermissionsCaKey), join(join(priv, "ca"), "ca.cnf")}) {
    if (!fs::exists(f)) {
      throw SecurityError(f + ": missing (is '" + keystore + "' a keystore? run `hyfcq security init`)");
    }
  }
  const std::string final_dir = enclave_dir(keystore, enclave);
  const std::string dir = final_dir + ".new";
  std::error_code ec;
  fs::remove_all(dir, ec);
  make_dir(dir, 0755);
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  const int64_t start = now - options.backdate_days * kSecondsPerDay;
  const int64_t end = start + std::max<int64_t>(1, options.validity_days) * kSecondsPerDay;
  const std::string key = join(dir, "key.pem"), csr = join(dir, "cert.csr"), cert = join(dir, "cert.pem");
  const std::string subject = "CN=" + enclave;
  create_private_file(key);
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key}, key);
  openssl({"req", "-new", "-key", key, "-subj", "/" + subject, "-out", csr}, csr);
  openssl({"ca", "-batch", "-config", join(join(priv, "ca"), "ca.cnf"), "-cert",
           join(pub, kIdentityCaCert), "-keyfile", join(priv, kIdentityCaKey), "-in", csr, "-out",
           cert, "-startdate", utc_text(start, false), "-enddate", utc_text(end, false), "-notext",
           "-subj", "/" + subject},
          cert);
  fs::remove(csr, ec);
  write_text(join(dir, "permissions.xml"),
             permissions_xml(subject, utc_text(start, true), utc_text(end, true), options.domains,
                             options.topics));
  sign_document(join(dir, "permissions.xml"), join(dir, "permissions.p7s"),
                join(pub, kPermissionsCaCert), join(priv, kPermissionsCaKey));
  for (const char* f : {kIdentityCaCert, kPermissionsCaCert, "governance.p7s"}) {
    fs::copy_file(join(pub, f), join(dir, f), fs::copy_options::overwrite_existing, ec);
    if (ec) throw SecurityError(join(dir, f) + ": cannot copy: " + ec.message());
  }
  fs::remove_all(final_dir, ec);
  fs::rename(dir, final_dir, ec);
  if (ec) throw SecurityError(final_dir + ": cannot create: " + ec.message());
}

CheckResult check_enclave(const std::string& keystore, const std::string& enclave) {
  const std::string d = enclave_dir(keystore, enclave);
  if (!fs::is_directory(d)) {
    return problem(Status::kMissing, d,
                   "missing: no enclave '" + enclave + "' in keystore '" + keystore +
                       "' (create it with `hyfcq security enclave " + keystore + " " + enclave + " ...`)");
  }
  for (const auto& f : enclave_files(keystore, enclave)) {
    if (!fs::exists(f)) return problem(Status::kMissing, f, "missing");
    std::ifstream in(f);
    if (!in || in.peek() == std::ifstream::traits_type::eof()) {
      return problem(in ? Status::kInvalid : Status::kUnreadable, f,
                     in ? "empty" : std::string("unreadable: ") + std::strerror(errno));
    }
  }
  const std::string id_ca = join(d, kIdentityCaCert), perm_ca = join(d, kPermissionsCaCert);
  const std::string cert = join(d, "cert.pem"), key = join(d, "key.pem");
  try {
    // Certificate: issued by the identity CA, within its validity (and the CA's).
    const ToolResult v = run_tool({"openssl", "verify", "-CAfile", id_ca, cert});
    if (v.exit_code != 0) {
      const std::string text = v.out + v.err;
      if (text.find("has expired") != std::string::npos) {
        // "error 10 at 1 depth lookup" = the CA certificate, at 0 = the enclave's.
        const bool ca_expired = text.find("at 1 depth") != std::string::npos;
        const std::string& expired = ca_expired ? id_ca : cert;
        const ToolResult dates = run_tool({"openssl", "x509", "-in", expired, "-noout", "-enddate"});
        std::string end = dates.out;
        while (!end.empty() && end.back() == '\n') end.pop_back();
        return problem(Status::kExpired, expired,
                       std::string(ca_expired ? "CA " : "") + "certificate has expired (" + end + ")");
      }
      if (text.find("not yet valid") != std::string::npos) {
        return problem(Status::kNotYetValid, cert, "certificate is not yet valid");
      }
      return problem(Status::kBadSignature, cert,
                     "not issued by the identity CA " + id_ca + " (openssl: " + first_line(text) + ")");
    }
    // Key belongs to the certificate.
    const ToolResult kp = run_tool({"openssl", "pkey", "-in", key, "-pubout"});
    if (kp.exit_code != 0) {
      return problem(Status::kInvalid, key, "not a private key (openssl: " + first_line(kp.err) + ")");
    }
    const ToolResult cp = run_tool({"openssl", "x509", "-in", cert, "-noout", "-pubkey"});
    if (cp.exit_code != 0 || cp.out != kp.out) {
      return problem(Status::kMismatch, key, "does not belong to " + cert);
    }
    // Governance and permissions: signed by the permissions CA.
    std::string content;
    CheckResult r = verify_signed(join(d, "governance.p7s"), perm_ca, &content);
    if (!r.ok()) return r;
    if (content.find("<domain_access_rules>") == std::string::npos) {
      return problem(Status::kInvalid, join(d, "governance.p7s"), "not a governance document");
    }
    const std::string perm = join(d, "permissions.p7s");
    r = verify_signed(perm, perm_ca, &content);
    if (!r.ok()) return r;
    // permissions.xml (what `list` shows and people edit) must be what was signed: an edit
    // without re-signing is not in force (Fast DDS reads the .p7s) and must not look valid.
    const std::string perm_xml = join(d, "permissions.xml");
    if (without_cr(read_text(perm_xml)) != without_cr(content)) {
      return problem(Status::kMismatch, perm_xml,
                     "differs from the signed " + perm + " (edited without re-signing: re-create the enclave "
                     "with `hyfcq security enclave`)");
    }
    const ToolResult subj =
        run_tool({"openssl", "x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"});
    std::string subject = subj.out;
    if (subject.rfind("subject=", 0) == 0) subject = subject.substr(8);
    while (!subject.empty() && (subject.back() == '\n' || subject.back() == ' ')) subject.pop_back();
    const std::string granted = xml_element(content, "subject_name");
    if (granted != subject) {
      return problem(Status::kMismatch, perm,
                     "subject_name '" + granted + "' is not the certificate's subject '" + subject + "'");
    }
    const std::string not_before = xml_element(content, "not_before");
    const std::string not_after = xml_element(content, "not_after");
    if (not_before.size() < 19 || not_after.size() < 19) {
      return problem(Status::kInvalid, perm, "no <validity> with not_before/not_after");
    }
    const std::string now = utc_text(static_cast<int64_t>(std::time(nullptr)), true);
    if (now > not_after) return problem(Status::kExpired, perm, "permissions expired at " + not_after);
    if (now < not_before) {
      return problem(Status::kNotYetValid, perm, "permissions not valid before " + not_before);
    }
  } catch (const SecurityError& e) {
    return problem(Status::kToolFailed, d, e.what());
  }
  return {};
}

std::vector<std::string> list_enclaves(const std::string& keystore) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(join(keystore, "enclaves"), ec)) {
    throw SecurityError(keystore + ": not a keystore (no " + join(keystore, "enclaves") +
                        "; create one with `hyfcq security init " + keystore + "`)");
  }
  for (const auto& e : fs::directory_iterator(join(keystore, "enclaves"), ec)) {
    const std::string n = e.path().filename().string();
    const bool staging = n.size() > 4 && n.compare(n.size() - 4, 4, ".new") == 0;
    if (e.is_directory() && valid_enclave_name(n) && !staging) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

TopicPermissions read_enclave_topics(const std::string& keystore, const std::string& enclave) {
  const std::string xml = read_text(join(enclave_dir(keystore, enclave), "permissions.xml"));
  TopicPermissions t;
  for (const auto& block : elements(xml, "publish")) {
    for (const auto& name : elements(block, "topic")) t.publish.insert(name);
  }
  for (const auto& block : elements(xml, "subscribe")) {
    for (const auto& name : elements(block, "topic")) t.subscribe.insert(name);
  }
  return t;
}

std::vector<std::pair<std::string, std::string>> participant_properties(
    const std::string& keystore, const std::string& enclave) {
  const std::string d = fs::absolute(enclave_dir(keystore, enclave)).lexically_normal().string();
  const auto uri = [&d](const char* f) { return "file://" + join(d, f); };  // Fast DDS: file://PATH
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", uri(kIdentityCaCert)},
          {auth + "identity_certificate", uri("cert.pem")},
          {auth + "private_key", uri("key.pem")},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", uri(kPermissionsCaCert)},
          {access + "governance", uri("governance.p7s")},
          {access + "permissions", uri("permissions.p7s")},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

// ---------------------------------------------------------------- tools

ToolResult run_tool(const std::vector<std::string>& argv,
                    const std::map<std::string, std::string>& env_set,
                    const std::vector<std::string>& env_unset) {
  if (argv.empty()) throw SecurityError("run_tool: empty command");
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) throw SecurityError(std::string("pipe: ") + std::strerror(errno));
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw SecurityError(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  // Environment: ours, minus env_unset, with env_set.
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    if (env_set.count(key) ||
        std::find(env_unset.begin(), env_unset.end(), key) != env_unset.end()) {
      continue;
    }
    env.push_back(entry);
  }
  for (const auto& [k, v] : env_set) env.push_back(k + "=" + v);
  std::vector<char*> envp, args;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& a : argv_copy) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    throw SecurityError("cannot run '" + argv[0] + "': " + std::strerror(rc) +
                        (argv[0] == "openssl" ? " (install the Debian package openssl)" : ""));
  }
  ToolResult result;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof(buf));
      if (n > 0) {
        sinks[i]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

}  // namespace hyfcq::runtime::security
