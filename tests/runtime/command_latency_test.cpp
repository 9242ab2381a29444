// The command latency's measurement on synthetic timestamps: a board taking each command a
// known time after its computation, reporting which one it has taken every report period.

#include "ddmr/runtime/command_latency.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace ddmr::runtime {
namespace {

constexpr std::int64_t kUs = 1'000;
constexpr std::int64_t kMs = 1'000'000;

/// A board that reports every `report_ns` (sampled at multiples of it, from 1 s) the newest
/// command taken by then; commands computed every `period_ns` at `phase_ns` past a report,
/// written `write_ns` after their computation and taken `latency_ns` after it.
void drive(CommandLatency& m, std::int64_t report_ns, std::int64_t period_ns, std::int64_t phase_ns,
           std::int64_t write_ns, std::int64_t latency_ns, int commands) {
  const std::int64_t t0 = 1'000 * kMs;
  std::uint32_t taken = 0;
  int next = 0;  // the next command to write
  for (std::int64_t sample = t0; next < commands || taken < static_cast<std::uint32_t>(commands);
       sample += report_ns) {
    // Every command computed by now is written (in time order); the board takes those due.
    while (next < commands && t0 + phase_ns + next * period_ns + write_ns <= sample) {
      hal::WheelCommand c;
      c.sequence = static_cast<std::uint32_t>(next + 1);
      c.host_send_ns = t0 + phase_ns + next * period_ns;
      m.on_written(c, c.host_send_ns + write_ns);
      ++next;
    }
    while (taken < static_cast<std::uint32_t>(next) &&
           t0 + phase_ns + static_cast<std::int64_t>(taken) * period_ns + latency_ns <= sample) {
      ++taken;
    }
    hal::SensorFrame f;
    f.last_command_sequence = taken;
    f.board_sample_host_ns = sample;
    m.on_report(f);
  }
}

TEST(CommandLatency, ALatencyLongerThanAReportPeriodIsMeasuredWithinHalfAReportPeriod) {
  // 12 ms from computation to the board, reports every 5 ms, commands every 10 ms; the
  // commands' phase to the reports swept over one report period (a step of 0.1 ms). A
  // command is named first by the report after it was taken, a uniform 0..5 ms later: the
  // middle of the 5 ms before that report is the latency to within 2.5 ms, and the errors
  // average out over the phases (closed form: uniform on [-2.5, 2.5) ms, median 0).
  CommandLatency m;
  for (std::int64_t phase = 0; phase < 5 * kMs; phase += 100 * kUs) {
    drive(m, 5 * kMs, 10 * kMs, phase, 300 * kUs, 12 * kMs, 4);
  }
  const rt::LatencyHistogram& h = m.histogram();
  EXPECT_EQ(h.count(), 50u * 4u);
  EXPECT_NEAR(h.percentile_us(0.5), 12'000.0, 200.0);  // a 0.1 ms phase step, 1 us buckets
  EXPECT_GE(h.min_ns(), 12 * kMs - 2'500 * kUs);
  EXPECT_LE(h.max_ns(), 12 * kMs + 2'500 * kUs);
}

TEST(CommandLatency, AShortLatencyIsBoundedByTheWriteNotTheReportBefore) {
  // Computed 1 ms after a report, written 0.5 ms later, taken 2 ms after its computation;
  // reports every 5 ms. The report 4 ms after the command's computation names it: taken in
  // [written, that report] = [1.5, 5] ms past the report before, whose middle is 3.25 ms:
  // 2.25 ms after its computation.
  CommandLatency m;
  drive(m, 5 * kMs, 10 * kMs, 1 * kMs, 500 * kUs, 2 * kMs, 10);
  EXPECT_EQ(m.histogram().count(), 10u);
  EXPECT_EQ(m.histogram().min_ns(), 2'250 * kUs);
  EXPECT_EQ(m.histogram().max_ns(), 2'250 * kUs);
}

TEST(CommandLatency, ReportsNamingNoCommandKnownOrTheSameOneAgainMeasureNothing) {
  CommandLatency m;
  hal::WheelCommand c;
  c.sequence = 7;
  c.host_send_ns = 10 * kMs;
  m.on_written(c, 10 * kMs);
  hal::SensorFrame f;
  f.board_sample_host_ns = 12 * kMs;
  f.last_command_sequence = 7;
  m.on_report(f);  // the first report: no report before it bounds the taking
  f.board_sample_host_ns = 17 * kMs;
  m.on_report(f);               // the same command again
  f.last_command_sequence = 9;  // never written (the serial link's 0 for an unknown echo)
  f.board_sample_host_ns = 22 * kMs;
  m.on_report(f);
  f.last_command_sequence = 0;
  f.board_sample_host_ns = 27 * kMs;
  m.on_report(f);
  EXPECT_EQ(m.histogram().count(), 0u);
}

}  // namespace
}  // namespace ddmr::runtime
