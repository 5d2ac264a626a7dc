// Keystore and enclave checks (hyfcq::runtime::security): documents, signatures, tamper and
// expiry detection, key/certificate mismatch. Uses the openssl tool; no DDS.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hyfcq/runtime/security.hpp"

namespace {

namespace fs = std::filesystem;
namespace sec = hyfcq::runtime::security;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

/// A fresh keystore in a temporary directory per test suite.
class Keystore : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/hyfcq_keystore_test_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    root_ = tmpl;
    ks_ = (root_ / "ks").string();
    sec::init_keystore(ks_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static sec::EnclaveOptions talker_options() {
    sec::EnclaveOptions o;
    o.topics.publish = {"rt/hyfcq/ping"};
    o.topics.subscribe = {"rt/hyfcq/pong"};
    return o;
  }

  static inline fs::path root_;
  static inline std::string ks_;
};

TEST(SecurityDocuments, GovernanceProtectsEverything) {
  const std::string g = sec::governance_xml({0, 230});
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<liveliness_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<topic_expression>*</topic_expression>"), std::string::npos);
  EXPECT_NE(g.find("<enable_write_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<enable_read_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<data_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<min>0</min><max>230</max>"), std::string::npos);
}

TEST(SecurityDocuments, PermissionsListExactTopicsAndDenyByDefault) {
  sec::TopicPermissions t;
  t.publish = {"rt/fmu/in/vehicle_rates_setpoint"};
  t.subscribe = {"rt/hyfcq/odometry", "rt/hyfcq/aerial_command"};
  const std::string p =
      sec::permissions_xml("CN=actuator_bridge", "2026-01-01T00:00:00", "2027-01-01T00:00:00", {3, 3}, t);
  EXPECT_EQ(sec::xml_element(p, "subject_name"), "CN=actuator_bridge");
  EXPECT_EQ(sec::xml_element(p, "not_after"), "2027-01-01T00:00:00");
  EXPECT_EQ(sec::xml_element(sec::xml_element(p, "publish"), "topic"), "rt/fmu/in/vehicle_rates_setpoint");
  EXPECT_NE(sec::xml_element(p, "subscribe").find("rt/hyfcq/odometry"), std::string::npos);
  EXPECT_EQ(sec::xml_element(p, "default"), "DENY");
  EXPECT_NE(p.find("<min>3</min><max>3</max>"), std::string::npos);
  // An enclave without topics has no allow rule at all.
  EXPECT_EQ(sec::permissions_xml("CN=x", "a", "b", {}, {}).find("allow_rule"), std::string::npos);
}

TEST(SecurityDocuments, EnclaveNames) {
  EXPECT_TRUE(sec::valid_enclave_name("actuator_bridge"));
  EXPECT_TRUE(sec::valid_enclave_name("robot-1.bridge"));
  EXPECT_FALSE(sec::valid_enclave_name(""));
  EXPECT_FALSE(sec::valid_enclave_name("a/b"));
  EXPECT_FALSE(sec::valid_enclave_name("CN=x,O=y"));
  EXPECT_FALSE(sec::valid_enclave_name(".hidden"));
}

TEST_F(Keystore, InitCreatesCasGovernanceAndPrivateKeysOnlyOwnerCanRead) {
  for (const char* f : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                        "public/governance.p7s", "private/identity_ca.key.pem",
                        "private/permissions_ca.key.pem"}) {
    EXPECT_TRUE(fs::exists(fs::path(ks_) / f)) << f;
  }
  struct stat st {};
  ASSERT_EQ(stat((fs::path(ks_) / "private/identity_ca.key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(stat((fs::path(ks_) / "private").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0077, 0u);
  // The governance is signed by the permissions CA.
  const sec::ToolResult v = sec::run_tool({"openssl", "smime", "-verify", "-in", ks_ + "/public/governance.p7s",
                                           "-CAfile", ks_ + "/public/permissions_ca.cert.pem", "-text"});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("<domain_access_rules>"), std::string::npos);
  // A second init of the same directory is refused.
  EXPECT_THROW(sec::init_keystore(ks_), sec::SecurityError);
}

TEST_F(Keystore, ValidEnclavePassesTheCheck) {
  sec::create_enclave(ks_, "talker", talker_options());
  const sec::CheckResult r = sec::check_enclave(ks_, "talker");
  EXPECT_TRUE(r.ok()) << r.message();
  const sec::TopicPermissions t = sec::read_enclave_topics(ks_, "talker");
  EXPECT_EQ(t.publish, std::set<std::string>{"rt/hyfcq/ping"});
  EXPECT_EQ(t.subscribe, std::set<std::string>{"rt/hyfcq/pong"});
  struct stat st {};
  ASSERT_EQ(stat(sec::enclave_dir(ks_, "talker").append("/key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const auto props = sec::participant_properties(ks_, "talker");
  ASSERT_FALSE(props.empty());
  bool has_crypto = false;
  for (const auto& [k, v] : props) {
    if (k == "dds.sec.crypto.plugin") has_crypto = v == "builtin.AES-GCM-GMAC";
    if (v.rfind("file://", 0) == 0) {
      EXPECT_TRUE(fs::exists(v.substr(7))) << v;
    }
  }
  EXPECT_TRUE(has_crypto);
  const std::vector<std::string> names = sec::list_enclaves(ks_);
  EXPECT_NE(std::find(names.begin(), names.end(), "talker"), names.end());
}

TEST_F(Keystore, TamperedPermissionsFailWithTheFileAndReason) {
  sec::create_enclave(ks_, "tampered", talker_options());
  const fs::path p7s = fs::path(sec::enclave_dir(ks_, "tampered")) / "permissions.p7s";
  std::string text = read(p7s);
  const size_t at = text.find("rt/hyfcq/ping");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "rt/fmu/in/*xx");  // grant itself more, same length
  write(p7s, text);
  const sec::CheckResult r = sec::check_enclave(ks_, "tampered");
  EXPECT_EQ(r.status, sec::Status::kBadSignature) << r.message();
  EXPECT_EQ(r.file, p7s.string());
  EXPECT_NE(r.reason.find("modified after signing"), std::string::npos) << r.reason;
}

TEST_F(Keystore, ExpiredCertificateFails) {
  sec::EnclaveOptions o = talker_options();
  o.validity_days = 1;
  o.backdate_days = 2;
  sec::create_enclave(ks_, "expired", o);
  const sec::CheckResult r = sec::check_enclave(ks_, "expired");
  EXPECT_EQ(r.status, sec::Status::kExpired) << r.message();
  EXPECT_EQ(fs::path(r.file).filename(), "cert.pem");
  EXPECT_NE(r.reason.find("expired"), std::string::npos);
}

TEST_F(Keystore, ForeignCertificateAndWrongKeyFail) {
  sec::create_enclave(ks_, "a", talker_options());
  sec::create_enclave(ks_, "b", talker_options());
  // b's key with a's certificate.
  const fs::path a = sec::enclave_dir(ks_, "a"), b = sec::enclave_dir(ks_, "b");
  fs::copy_file(b / "key.pem", a / "key.pem", fs::copy_options::overwrite_existing);
  sec::CheckResult r = sec::check_enclave(ks_, "a");
  EXPECT_EQ(r.status, sec::Status::kMismatch) << r.message();
  EXPECT_EQ(r.file, (a / "key.pem").string());
  // A certificate from another keystore's identity CA.
  const std::string other = (root_ / "other").string();
  sec::init_keystore(other);
  sec::create_enclave(other, "b", talker_options());
  fs::copy_file(fs::path(sec::enclave_dir(other, "b")) / "cert.pem", b / "cert.pem",
                fs::copy_options::overwrite_existing);
  r = sec::check_enclave(ks_, "b");
  EXPECT_EQ(r.status, sec::Status::kBadSignature) << r.message();
  EXPECT_EQ(r.file, (b / "cert.pem").string());
  // Permissions signed by the other keystore's permissions CA.
  sec::create_enclave(ks_, "c", talker_options());
  const fs::path c = sec::enclave_dir(ks_, "c");
  fs::copy_file(fs::path(sec::enclave_dir(other, "b")) / "permissions.p7s", c / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  r = sec::check_enclave(ks_, "c");
  EXPECT_EQ(r.status, sec::Status::kBadSignature) << r.message();
  EXPECT_EQ(r.file, (c / "permissions.p7s").string());
}

TEST_F(Keystore, MissingFilesAndEnclavesAreNamed) {
  sec::create_enclave(ks_, "partial", talker_options());
  const fs::path gov = fs::path(sec::enclave_dir(ks_, "partial")) / "governance.p7s";
  fs::remove(gov);
  sec::CheckResult r = sec::check_enclave(ks_, "partial");
  EXPECT_EQ(r.status, sec::Status::kMissing);
  EXPECT_EQ(r.file, gov.string());
  r = sec::check_enclave(ks_, "nobody");
  EXPECT_EQ(r.status, sec::Status::kMissing);
  EXPECT_NE(r.reason.find("no enclave 'nobody'"), std::string::npos);
  EXPECT_THROW(sec::create_enclave((root_ / "not_a_keystore").string(), "x", talker_options()),
               sec::SecurityError);
  EXPECT_THROW(sec::create_enclave(ks_, "bad/name", talker_options()), sec::SecurityError);
}

}  // namespace
