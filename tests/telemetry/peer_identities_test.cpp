#include "ddmr/telemetry/peer_identities.hpp"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "ddmr/security/keystore_builder.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/topic_grants.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

// Under AddressSanitizer: deleting a participant that had a writer trips a new/delete size
// mismatch inside Debian's Fast DDS 2.9.1 (its StatisticsWriterImpl is allocated as 88 bytes
// and deleted as its 56-byte base), not in ddmr's code; this executable only asks ASan not to
// stop there.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}

namespace ddmr::telemetry {
namespace {

using eprosima::fastrtps::rtps::GuidPrefix_t;

// The GUID prefix Fast DDS's PKI-DH gives a participant whose certificate has `cert`'s
// subject (DDS Security 1.1, 9.3.3: bit 0 set, bits 1..47 the first 47 bits of SHA-256 of
// the subject's DER as the certificate encodes it; the rest is the candidate's).
GuidPrefix_t prefix_of(X509* cert) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EXPECT_EQ(X509_NAME_digest(X509_get_subject_name(cert), EVP_sha256(), md, &n), 1);
  GuidPrefix_t p;
  for (int i = 0; i < 12; ++i) {
    p.value[i] = static_cast<unsigned char>(0x5a + i);
  }
  p.value[0] = static_cast<unsigned char>(0x80 | (md[0] >> 1));
  for (int i = 1; i < 6; ++i) {
    p.value[i] = static_cast<unsigned char>((md[i - 1] << 7) | (md[i] >> 1));
  }
  return p;
}

class PeerIdentitiesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("ddmr-peer-identities-" + std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    security::create_keystore(root_.string(), 1);
    security::create_enclave(root_.string(), "op1", security::Role::kOperator,
                             topic_grants(security::Role::kOperator), 1);
    std::FILE* f = std::fopen((root_ / "enclaves/op1/cert.pem").c_str(), "r");
    ASSERT_NE(f, nullptr);
    cert_ = PEM_read_X509(f, nullptr, nullptr, nullptr);
    std::fclose(f);
    ASSERT_NE(cert_, nullptr);
  }
  void TearDown() override {
    X509_free(cert_);
    std::filesystem::remove_all(root_);
  }
  std::filesystem::path root_;
  X509* cert_ = nullptr;
};

TEST_F(PeerIdentitiesTest, TheDeclaredSubjectOfTheCertificateMatchesItsGuid) {
  // The certificate `ddmr keys` made, read by OpenSSL as Fast DDS reads it: its one-line
  // subject is what a participant declares in dds.cert.sn.
  char* oneline = X509_NAME_oneline(X509_get_subject_name(cert_), nullptr, 0);
  const std::string subject = oneline;
  OPENSSL_free(oneline);
  ASSERT_EQ(subject, "/CN=op1");
  const GuidPrefix_t p = prefix_of(cert_);
  EXPECT_TRUE(subject_matches_guid(subject, p));
  EXPECT_EQ(PeerIdentities::name_for(true, p, subject, "ddmr ctl"), "/CN=op1");
}

TEST_F(PeerIdentitiesTest, AnotherSubjectDeclaredOnThatGuidIsNotBelieved) {
  const GuidPrefix_t p = prefix_of(cert_);
  EXPECT_FALSE(subject_matches_guid("/CN=alice", p));
  const std::string name = PeerIdentities::name_for(true, p, "/CN=alice", "ddmr ctl");
  EXPECT_EQ(name.find("alice"), std::string::npos) << name;
  EXPECT_NE(name.find("not its certificate's"), std::string::npos) << name;
  // One bit of the 47 flipped: not the same certificate.
  GuidPrefix_t q = p;
  q.value[3] ^= 0x10;
  EXPECT_FALSE(subject_matches_guid("/CN=op1", q));
  // Bit 0 clear: not a PKI-DH participant key at all.
  GuidPrefix_t r = p;
  r.value[0] &= 0x7f;
  EXPECT_FALSE(subject_matches_guid("/CN=op1", r));
}

TEST_F(PeerIdentitiesTest, UndeclaredAndUnparseableSubjectsNameTheGuidOnly) {
  const GuidPrefix_t p = prefix_of(cert_);
  EXPECT_NE(PeerIdentities::name_for(true, p, "", "x").find("no subject declared"),
            std::string::npos);
  for (const char* bad : {"CN=op1", "/CN=op1/", "/CN", "/CN=a=b", "/CN=op1\x1b[2K"}) {
    EXPECT_FALSE(subject_matches_guid(bad, p)) << bad;
  }
}

TEST(PeerIdentities, UnsecuredNamesAreMarkedAndEscaped) {
  GuidPrefix_t p;
  const std::string name =
      PeerIdentities::name_for(false, p, "/CN=op1", "evil\x1b]0;t\a\r\n\"quoted\"");
  EXPECT_EQ(name, "unauthenticated: evil\\x1b]0;t\\x07\\x0d\\x0a\\\"quoted\\\"");
  // Unsecured, a declared subject means nothing.
  EXPECT_EQ(PeerIdentities::name_for(false, p, "/CN=op1", "ddmr ctl"), "unauthenticated: ddmr ctl");
}

}  // namespace
}  // namespace ddmr::telemetry

namespace ddmr::telemetry {
namespace {

// A writer's partitions, as discovery reports them, decide which robot it may speak for.
TEST(PeerIdentities, AWriterMaySpeakOnlyForTheRobotOfItsPartition) {
  using namespace eprosima::fastdds::dds;
  DdsConfig config;
  config.domain_id = 190 + static_cast<int>(::getpid() % 10);  // docs/testing.md, "DDS domains"
  PeerIdentities peers;
  DdsParticipant listener(config, "listener", &peers);
  DdsParticipant other(config, "writer");
  Publisher* pub = other.get()->create_publisher(publisher_qos(robot_partition("robot-a")));
  ASSERT_NE(pub, nullptr);
  DataWriter* w = create_writer(*other.get(), *pub, TopicId::kRobotState);
  Publisher* wild = other.get()->create_publisher(publisher_qos(kAllRobotsPartition));
  DataWriter* w_wild = create_writer(*other.get(), *wild, TopicId::kEvents);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!peers.writer_may_publish(w->guid(), "robot-a") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(peers.writer_may_publish(w->guid(), "robot-a"));
  EXPECT_FALSE(peers.writer_may_publish(w->guid(), "robot-b"));
  EXPECT_FALSE(peers.writer_may_publish(w_wild->guid(), "robot-a"));  // a wildcard grants none
}

}  // namespace
}  // namespace ddmr::telemetry
