#include "boot_record.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

// The firmware's boot rules (firmware/src/boot_record.hpp), protocol v2: what survives a
// reset, and what HELLO says about it.
namespace ddmr::firmware {
namespace {

using protocol::kHelloCountsKept;
using protocol::kHelloMovingAtReset;
using protocol::kResetBrownOut;
using protocol::kResetExternal;
using protocol::kResetPowerOn;
using protocol::kResetWatchdog;

/// SRAM after a power loss: noise.
BootRecord noise(std::uint32_t seed) {
  BootRecord r;
  std::mt19937 g(seed);
  auto* bytes = reinterpret_cast<unsigned char*>(&r);
  for (std::size_t i = 0; i < sizeof r; ++i)
    bytes[i] = static_cast<unsigned char>(g());
  return r;
}

/// A first boot from noise, then the wheels counted to (left, right) and came to rest.
BootRecord booted_at_rest(std::int32_t left, std::int32_t right, BootOutcome* first) {
  BootRecord r = noise(1);
  *first = boot_record_start(r, kResetPowerOn, 0x1234u);
  quadrature_set(r.left, left);
  quadrature_set(r.right, right);
  boot_record_set_motion(r, false);
  return r;
}

TEST(BootRecord, PowerOnFromNoiseStartsANewEpochAtZero) {
  BootRecord r = noise(7);
  const BootOutcome o = boot_record_start(r, kResetPowerOn, 0xCAFEu);
  EXPECT_EQ(o.flags, 0);
  EXPECT_EQ(o.reset_cause, kResetPowerOn);
  EXPECT_NE(o.boot_id, 0u);
  EXPECT_NE(o.count_epoch, 0u);
  EXPECT_EQ(r.left.count, 0);
  EXPECT_EQ(r.right.count, 0);
  EXPECT_TRUE(quadrature_valid(r.left));
  EXPECT_TRUE(boot_record_header_valid(r));
}

TEST(BootRecord, PowerOnIdsDependOnTheEntropy) {
  BootRecord a = noise(7);
  BootRecord b = noise(7);
  const BootOutcome oa = boot_record_start(a, kResetPowerOn, 1u);
  const BootOutcome ob = boot_record_start(b, kResetPowerOn, 2u);
  EXPECT_NE(oa.boot_id, ob.boot_id);
  EXPECT_NE(oa.count_epoch, ob.count_epoch);
}

TEST(BootRecord, ExternalResetAtRestKeepsCountsAndEpoch) {
  BootOutcome first;
  BootRecord r = booted_at_rest(27358, -27437, &first);
  const BootOutcome o = boot_record_start(r, kResetExternal, 0u);
  EXPECT_EQ(o.flags, kHelloCountsKept);
  EXPECT_EQ(o.count_epoch, first.count_epoch);
  EXPECT_EQ(o.boot_id, first.boot_id + 1);
  EXPECT_EQ(r.left.count, 27358);
  EXPECT_EQ(r.right.count, -27437);
}

TEST(BootRecord, WatchdogResetAtRestKeepsCountsAndEpoch) {
  BootOutcome first;
  BootRecord r = booted_at_rest(5, 6, &first);
  const BootOutcome o = boot_record_start(r, kResetWatchdog, 0u);
  EXPECT_EQ(o.flags, kHelloCountsKept);
  EXPECT_EQ(o.count_epoch, first.count_epoch);
  EXPECT_EQ(o.reset_cause, kResetWatchdog);
}

// Behind the stock stk500v2 bootloader MCUSR reads 0: the record alone decides.
TEST(BootRecord, UnknownCauseTrustsAValidRecord) {
  BootOutcome first;
  BootRecord r = booted_at_rest(100, 200, &first);
  const BootOutcome o = boot_record_start(r, 0, 0u);
  EXPECT_EQ(o.flags, kHelloCountsKept);
  EXPECT_EQ(o.count_epoch, first.count_epoch);
  EXPECT_EQ(r.left.count, 100);
}

TEST(BootRecord, ResetWhileMovingKeepsCountsInANewEpoch) {
  BootOutcome first;
  BootRecord r = booted_at_rest(100, 200, &first);
  boot_record_set_motion(r, true);
  const BootOutcome o = boot_record_start(r, kResetExternal, 0u);
  EXPECT_EQ(o.flags, kHelloCountsKept | kHelloMovingAtReset);
  EXPECT_EQ(o.count_epoch, first.count_epoch + 1);
  EXPECT_EQ(r.left.count, 100);
  EXPECT_EQ(r.right.count, 200);
}

// Until the first control period has looked at the wheels, a boot counts as moving.
TEST(BootRecord, AResetBeforeTheFirstControlPeriodCountsAsMoving) {
  BootOutcome first;
  BootRecord r = booted_at_rest(1, 2, &first);
  const BootOutcome second = boot_record_start(r, kResetExternal, 0u);
  const BootOutcome third = boot_record_start(r, kResetExternal, 0u);
  EXPECT_EQ(third.flags, kHelloCountsKept | kHelloMovingAtReset);
  EXPECT_EQ(third.count_epoch, second.count_epoch + 1);
}

TEST(BootRecord, PowerOnOrBrownOutWithAValidRecordRestartsTheCounts) {
  for (const std::uint8_t cause : {std::uint8_t{kResetPowerOn}, std::uint8_t{kResetBrownOut},
                                   std::uint8_t{kResetBrownOut | kResetExternal}}) {
    BootOutcome first;
    BootRecord r = booted_at_rest(100, 200, &first);
    const BootOutcome o = boot_record_start(r, cause, 0u);
    EXPECT_EQ(o.flags, 0) << int{cause};
    EXPECT_EQ(o.count_epoch, first.count_epoch + 1);
    EXPECT_EQ(o.boot_id, first.boot_id + 1);
    EXPECT_EQ(r.left.count, 0);
  }
}

// A reset between the two stores of an encoder interrupt, or a stray write.
TEST(BootRecord, ACounterFailingItsCheckRestartsTheCounts) {
  BootOutcome first;
  BootRecord r = booted_at_rest(100, 200, &first);
  r.right.count = 201;  // count_inverse still ~200
  const BootOutcome o = boot_record_start(r, kResetExternal, 0u);
  EXPECT_EQ(o.flags, 0);
  EXPECT_EQ(o.count_epoch, first.count_epoch + 1);
  EXPECT_EQ(r.left.count, 0);
  EXPECT_EQ(r.right.count, 0);
}

TEST(BootRecord, AHeaderFailingItsCheckIsAPowerOn) {
  BootOutcome first;
  BootRecord r = booted_at_rest(100, 200, &first);
  r.count_epoch ^= 1u;  // header_crc no longer matches
  const BootOutcome o = boot_record_start(r, kResetExternal, 0x55u);
  EXPECT_EQ(o.flags, 0);
  EXPECT_NE(o.boot_id, first.boot_id + 1);
  EXPECT_EQ(r.left.count, 0);
}

TEST(BootRecord, IdsAreNeverZero) {
  BootOutcome first;
  BootRecord r = booted_at_rest(0, 0, &first);
  r.boot_id = 0xFFFFFFFFu;
  r.count_epoch = 0xFFFFFFFFu;
  r.header_crc = boot_record_header_crc(r);
  boot_record_set_motion(r, true);
  const BootOutcome o = boot_record_start(r, kResetExternal, 0u);
  EXPECT_EQ(o.boot_id, 1u);
  EXPECT_EQ(o.count_epoch, 1u);
}

TEST(BootRecord, OnlyTheFourDocumentedCauseBitsAreReported) {
  BootRecord r = noise(3);
  const BootOutcome o = boot_record_start(r, 0x1F, 0u);  // JTRF too
  EXPECT_EQ(o.reset_cause, 0x0F);
}

}  // namespace
}  // namespace ddmr::firmware
