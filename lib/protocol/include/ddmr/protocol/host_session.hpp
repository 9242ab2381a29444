#pragma once

// The host's side of docs/protocol.md as a pure state machine: bytes and the time in,
// events and bytes to send out; no I/O, no clock, no heap. The serial backend owns the port
// and feeds this; tests drive it with a scripted board. Host only (C++20): the firmware
// builds lib/protocol/src, and this lives in lib/protocol/host.
//
// What it decides, from the board's HELLOs and reports:
// - whether a board is acceptable (protocol version, counts per revolution, report rate,
//   capabilities against what the configuration expects): a mismatch is a refusal with
//   one line naming both values;
// - whether the board restarted (a new boot_id, or a report from an unknown boot), and if so
//   whether its encoder counts are still one unbroken series with the earlier ones (the same
//   count_epoch) or the motion made meanwhile is unknown (odometry_epoch is bumped);
// - which reports to trust: only those of the boot of the last accepted HELLO.
// Counts and the board's clock come out extended to 64 bits, continuous across wraps and
// across board restarts.

#include <cstddef>
#include <cstdint>

#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"

namespace ddmr::protocol {

struct HostSessionConfig {
  std::int64_t hello_retry_ns = 200'000'000;  ///< HELLO_REQUEST at most this often
  /// After the port is opened the host sends nothing for this long, unless a valid frame
  /// arrives first: opening resets the Mega, and a byte reaching its stock stk500v2
  /// bootloader (~1 s) holds it in programming mode, so the firmware would never start. The
  /// firmware sends its HELLO unprompted when it starts.
  std::int64_t open_quiet_ns = 1'200'000'000;
  std::uint32_t expected_counts_per_rev = 0;  ///< 0: not checked
  std::uint16_t expected_report_rate_hz = 0;  ///< 0: not checked
  std::uint16_t required_capabilities = 0;    ///< Capability bits the run needs
  /// The fastest a wheel's encoder can count, counts/s (the wheel speed limit times counts
  /// per radian); 0: not checked. A change of a wheel's counts between two trusted reports
  /// beyond kCountRateMargin times this over the time between them, plus kCountSlack, is
  /// taken as motion that was not measured (a new odometry epoch), whatever the board says
  /// of its counts (a board that lost power and reused its count epoch, say). The time is
  /// the board's clock within a boot and the host's across a restart.
  std::uint32_t max_counts_per_s = 0;
};

/// The margin over the wheel speed limit that a count change may show (a wheel coasting or
/// pushed a little past its commanded limit), and the counts a change may be off by anyway
/// (an edge counted at the report's instant).
inline constexpr double kCountRateMargin = 1.5;
inline constexpr double kCountSlack = 4.0;

/// The report rate against HELLO's report_rate_hz, timed on the board's clock over
/// kRatePairs pairs of reports that follow each other (consecutive sequence numbers: a lost
/// frame or a frame of another type between them leaves the pair out, so corruption does
/// not look like a slow board). Off is the ratio of the faster to the slower, less 1 (50 Hz
/// against 100 is 1.0 off, 87 Hz 0.15): more than kRateWarning is a warning (last_event(),
/// once a boot), more than kRateRefusal a refusal.
inline constexpr int kRatePairs = 50;
inline constexpr double kRateWarning = 0.10;
inline constexpr double kRateRefusal = 0.50;

enum class SessionEvent : std::uint8_t {
  kNone,
  kReport,    ///< report() holds a new trusted report
  kHello,     ///< a HELLO was accepted (first contact, an answer, or a restarted board)
  kRefused,   ///< the board was refused: refusal() says why; no report is trusted until
              ///< the port is reopened
  kDropped,   ///< a valid frame was not used (stale boot, before any HELLO, ...)
  kBoardInfo  ///< STATUS or HEARTBEAT: board_status() / uptime
};

enum class SessionState : std::uint8_t {
  kAwaitingHello,  ///< no HELLO of the board's current boot yet: reports are dropped
  kActive,         ///< reports of the known boot are trusted
  kRefused,
};

/// A trusted SENSOR_REPORT, extended.
struct BoardReport {
  std::uint16_t sequence = 0;
  std::uint64_t mcu_time_us = 0;  ///< the board's clock, continuous across its restarts
  std::int64_t left_counts = 0;   ///< cumulative, continuous while odometry_epoch holds
  std::int64_t right_counts = 0;
  std::int32_t imu_yaw_urad = 0;  ///< the IMU's own yaw (since the IMU's power-on)
  std::int32_t imu_yaw_rate_urad_s = 0;
  std::uint16_t status = 0;
  std::uint16_t last_command_seq = 0;
  /// +1 every time the counts stopped being one series with the earlier ones (a board
  /// power loss, a reset while moving). Motion between two epochs was not measured.
  std::uint32_t odometry_epoch = 0;
};

struct SessionCounters {
  std::uint64_t frames_ok = 0;  ///< valid frames of any type
  std::uint64_t reports = 0;    ///< trusted reports
  std::uint64_t sequence_gaps = 0;
  std::uint64_t dropped_reports = 0;  ///< valid but not trusted (unknown boot, refused)
  std::uint64_t foreign_frames = 0;   ///< another protocol version
  std::uint64_t hellos = 0;
  std::uint64_t board_restarts = 0;  ///< a HELLO or report of a new boot
  std::uint64_t hello_requests = 0;
  std::uint64_t malformed = 0;  ///< a known type with the wrong payload length
  /// Count changes beyond what the wheels can do (HostSessionConfig::max_counts_per_s):
  /// each one started a new odometry epoch.
  std::uint64_t implausible_counts = 0;
  /// Boots whose measured report rate was more than kRateWarning off HELLO's.
  std::uint64_t report_rate_warnings = 0;
  /// The board's command watchdog tripped (a STATUS entering kFaultCommandTimeout).
  std::uint64_t commands_expired = 0;
};

class HostSession {
 public:
  explicit HostSession(const HostSessionConfig& config) noexcept : config_(config) {}

  /// The port was (re)opened: a partial frame is forgotten, the host's frame counter starts
  /// at 0 again, a HELLO is requested once the bootloader's quiet time has passed,
  /// and reports are not trusted until one arrives. A refusal is forgotten too (the board
  /// may have been replaced); what is known of the board's counts is kept.
  void on_port_opened(std::int64_t now_ns) noexcept;

  /// One received byte. Real-time safe.
  SessionEvent feed(std::uint8_t byte, std::int64_t now_ns) noexcept;

  /// Bytes to send now (a HELLO_REQUEST when one is due), into `out` (kMaxWireFrame bytes at
  /// least); returns their count, 0 for none.
  std::size_t poll(std::int64_t now_ns, std::uint8_t* out, std::size_t cap) noexcept;

  /// A WHEEL_COMMAND frame with the next host sequence number into `out`; returns its length.
  /// 0 when no command may go out: to a refused or never accepted board, or while the board
  /// may be in its bootloader after the port opened. A known board that the session merely
  /// waits for a HELLO of (its reports stopped being trusted) still gets commands, so that
  /// zero commands reach it.
  std::size_t encode_command(std::int32_t left_mrad_s, std::int32_t right_mrad_s, std::uint8_t* out,
                             std::size_t cap) noexcept;
  /// The frame encode_command would build now, without using up its sequence number: the
  /// command kept ready to be sent later by someone else (the serial link's last word on a
  /// crash, rt::LastWord), valid until the next frame the session builds. 0 when
  /// encode_command would refuse.
  std::size_t preview_command(std::int32_t left_mrad_s, std::int32_t right_mrad_s,
                              std::uint8_t* out, std::size_t cap) const noexcept;

  /// The sequence number the next frame the session builds will carry (a command's, when
  /// encode_command builds it next): what the board's last_command_seq echoes.
  [[nodiscard]] std::uint16_t next_tx_sequence() const noexcept { return tx_sequence_; }
  [[nodiscard]] SessionState state() const noexcept { return state_; }
  [[nodiscard]] const BoardReport& report() const noexcept { return report_; }
  [[nodiscard]] const SessionCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DecoderCounters& decoder_counters() const noexcept {
    return decoder_.counters();
  }
  /// True once a HELLO was accepted; hello() is the last one.
  [[nodiscard]] bool has_board() const noexcept { return has_board_; }
  [[nodiscard]] const HelloMsg& hello() const noexcept { return hello_; }
  [[nodiscard]] std::uint16_t board_status() const noexcept { return board_status_; }
  [[nodiscard]] std::uint8_t board_fault() const noexcept { return board_fault_; }
  [[nodiscard]] std::uint32_t odometry_epoch() const noexcept { return odometry_epoch_; }
  /// Why the board was refused (empty unless state() is kRefused).
  [[nodiscard]] const char* refusal() const noexcept { return refusal_; }
  /// The last notable thing the board did ("board restarted (watchdog reset): counts
  /// kept"); empty at first. For the status line and the run's final report.
  [[nodiscard]] const char* last_event() const noexcept { return last_event_; }
  /// Why the odometry epoch last changed; empty while it never did.
  [[nodiscard]] const char* odometry_break() const noexcept { return odometry_break_; }

 private:
  SessionEvent on_frame(const Frame& f, std::int64_t now_ns) noexcept;
  SessionEvent on_hello(const Frame& f, std::int64_t now_ns) noexcept;
  // The steps of on_hello, for a well-formed HELLO of a board not refused (like the whole
  // session, real-time safe: no I/O, no clock, no heap):
  /// Counts a gap before a HELLO of the known boot; its number becomes the latest received.
  void take_hello_sequence(const Frame& f, const HelloMsg& h) noexcept;
  /// A non-HELLO frame's sequence number: counts the gap and returns true when it is ahead of
  /// the last one (sequence_ahead); else asks for a HELLO and returns false (drop it).
  [[nodiscard]] bool take_sequence(std::uint16_t sequence, std::int64_t now_ns) noexcept;
  /// True, and refused (refusal() says why), when its counts per revolution, report rate or
  /// capabilities are not what the configuration expects.
  [[nodiscard]] bool refuses_board(const HelloMsg& h) noexcept;
  /// Notes its board before hello_ becomes h: the first one, or a restart of the known one.
  void note_board(const HelloMsg& h) noexcept;
  /// A restart (a new boot_id): whether its counts continue the series, or odometry breaks.
  void note_restart(const HelloMsg& h) noexcept;
  SessionEvent on_report(const Frame& f, std::int64_t now_ns) noexcept;
  // The steps of on_report for a trusted report (real-time safe: no I/O, clock or heap):
  /// The first report of a boot: the extended clock's new base.
  void start_boot_clock(const SensorReportMsg& r, std::int64_t now_ns) noexcept;
  /// The counts' change since the last trusted report, taken, or a new odometry epoch when
  /// the series breaks (a restart that lost counts, or a change no wheel can make).
  void take_counts(const SensorReportMsg& r, bool first_of_boot, std::uint64_t elapsed_us) noexcept;
  /// Whether both wheels' count changes fit max_counts_per_s over elapsed_us.
  [[nodiscard]] bool plausible_change(std::int32_t d_left, std::int32_t d_right,
                                      std::uint64_t elapsed_us) const noexcept;
  /// Times a report that follows the last one directly against HELLO's rate; true when the
  /// board was refused for its rate.
  [[nodiscard]] bool refuses_report_rate(std::uint16_t sequence,
                                         std::uint32_t mcu_time_us) noexcept;
  void refuse(const char* fmt, unsigned long long board, unsigned long long host) noexcept;
  void refuse_version(std::uint8_t board_version) noexcept;
  void await_hello(std::int64_t now_ns) noexcept;
  [[nodiscard]] bool may_command() const noexcept;
  std::size_t encode(std::uint8_t type, const std::uint8_t* payload, std::uint8_t length,
                     std::uint8_t* out, std::size_t cap) noexcept;

  HostSessionConfig config_;
  FrameDecoder decoder_;
  SessionState state_ = SessionState::kAwaitingHello;
  SessionCounters counters_;
  BoardReport report_;
  HelloMsg hello_{};
  bool has_board_ = false;
  std::int64_t next_request_ns_ = 0;
  std::uint16_t tx_sequence_ = 0;
  bool have_rx_sequence_ = false;
  std::uint16_t rx_sequence_ = 0;
  // The report rate of this boot (refuses_report_rate).
  std::uint64_t rate_period_sum_us_ = 0;
  int rate_pairs_ = 0;
  bool rate_warned_ = false;
  std::uint16_t board_status_ = 0;
  std::uint8_t board_fault_ = 0;

  // Continuity of counts and clock across wraps and restarts.
  bool have_report_ = false;   ///< a report of the current boot was taken
  bool opened_quiet_ = false;  ///< since the port opened, nothing valid has arrived yet
  bool counts_break_ = false;  ///< the next report starts a new odometry epoch
  std::uint32_t odometry_epoch_ = 0;
  std::uint32_t last_raw_time_us_ = 0;
  std::int32_t last_raw_left_ = 0;
  std::int32_t last_raw_right_ = 0;
  std::uint64_t time_base_us_ = 0;  ///< extended time of raw 0 of the current boot
  std::uint64_t time_high_us_ = 0;  ///< wraps of the current boot's clock
  std::int64_t last_report_ns_ = 0;

  char refusal_[160] = {};
  char last_event_[160] = {};
  char odometry_break_[160] = {};
};

/// Serial-number arithmetic for 16-bit sequence numbers (RFC 1982, docs/protocol.md
/// "Sequence numbers"): `a` is ahead of `b` when 0 < (a - b) mod 65536 < 32768. Equal, behind,
/// and exactly halfway (32768, which RFC 1982 leaves undefined) are all "not ahead".
[[nodiscard]] constexpr bool sequence_ahead(std::uint16_t a, std::uint16_t b) noexcept {
  const auto d = static_cast<std::uint16_t>(a - b);
  return d != 0 && d < 0x8000u;
}

/// "power-on", "external reset (DTR)", "brown-out", "watchdog reset" or "unknown reset",
/// for a HELLO's reset_cause.
[[nodiscard]] const char* describe_reset_cause(std::uint8_t reset_cause) noexcept;

}  // namespace ddmr::protocol
