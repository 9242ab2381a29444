#pragma once

// The serial backend of the HAL: the real Arduino Mega 2560 over USB serial, speaking
// docs/protocol.md. It owns the port and nothing else: every protocol decision (which board
// is accepted, which reports are trusted, whether the counts are still one series across a
// board restart) is protocol::HostSession's. It survives unplug/replug: when the device goes
// away it closes the port and reopens the same path (a /dev/serial/by-id/ link) every
// reconnect interval. A board that is present but silent is not reset by the host (opening
// the port again would reset it through DTR); its own watchdogs stop the motors.
//
// Its last word (rt::LastWord): while a command may go out, the zero WHEEL_COMMAND with the
// session's next sequence number is kept pre-encoded, with the port's descriptor, for the
// fatal-signal handler to write; re-encoded after every frame the link sends, cleared
// before the port closes. Once the handler has run, the link writes nothing more.
// I/O thread only.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "ddmr/hal/board_clock_map.hpp"
#include "ddmr/hal/robot_link.hpp"
#include "ddmr/hal/serial_port.hpp"
#include "ddmr/protocol/host_session.hpp"

namespace ddmr::hal {

struct SerialLinkConfig {
  std::string device;  ///< e.g. /dev/serial/by-id/usb-Arduino...
  int baud = 115200;
  std::int64_t hello_timeout_ns = 2'500'000'000;  ///< the Mega's bootloader takes ~1 s
  std::int64_t reconnect_interval_ns = 200'000'000;
  /// The port is not reopened sooner than this after the last trusted report: opening it
  /// resets the Mega (DTR), which stops the encoder counting, so the wheels must be at rest
  /// by then (the board's 200 ms command watchdog plus the wheels' coast, ~0.4 s from the
  /// 10 rad/s limit on the realistic plant). A reset while they still turn loses motion.
  std::int64_t reopen_after_report_ns = 700'000'000;
  std::int64_t write_timeout_ns = 5'000'000;
  protocol::HostSessionConfig session;  ///< what the board's HELLO must say
  bool require_imu = false;             ///< adds the IMU to session.required_capabilities
};

class SerialLink final : public RobotLink {
 public:
  explicit SerialLink(const SerialLinkConfig& config);
  ~SerialLink() override { close(); }

  /// Opens the port and waits for the board's HELLO. A refused board (another protocol
  /// version, counts per revolution, report rate, capabilities) is an error naming both
  /// values: "firmware speaks protocol 1, this host speaks 2; ...". Not real-time safe.
  bool open(std::string& error) override;
  /// Polls the port up to timeout_ns; reconnects when the device went away. Not real-time
  /// safe (blocks; a reconnect allocates): I/O thread only. No ground truth: a real board
  /// (read_ground_truth is the interface's default, false).
  bool read_sensor(SensorFrame& frame, std::int64_t timeout_ns) override;
  /// Writes one COMMAND frame, waiting at most write_timeout_ns. I/O thread only.
  bool write_command(const WheelCommand& command) override;
  /// Any thread (atomics); real-time safe.
  [[nodiscard]] LinkCounters counters() const noexcept override;
  /// I/O thread only; allocation-free.
  [[nodiscard]] LinkStatus status(std::int64_t now_ns) const noexcept override;
  void close() override;
  [[nodiscard]] std::string_view name() const noexcept override { return "serial"; }

 private:
  bool connect(std::string& error);
  void disconnect(const std::string& why);
  /// Sends what the session wants sent (a due HELLO_REQUEST).
  void flush_session_output(std::int64_t now_ns);
  /// Feeds buffered bytes until a trusted report (true, `frame` filled) or the buffer ends.
  bool drain(SensorFrame& frame);
  void note_read(std::int64_t now_ns) noexcept;
  void publish_counters() noexcept;
  /// Publishes the zero command a crash would send now (or none, when no command may go
  /// out). Allocation-free.
  void arm_last_word() noexcept;
  /// Clears the last word, then closes the port.
  void close_port() noexcept;
  /// The host time at which the board sampled the report just taken (clock_map_, reseeded
  /// on the first report after a connect, of a new boot or of a new odometry epoch).
  std::int64_t board_sample_host_ns(std::uint64_t mcu_time_us, std::int64_t receive_ns) noexcept;

  /// The WheelCommand::sequence of the command whose frame carried `wire_sequence` (one of
  /// the last kSentKept written), 0 when none did: what a report's last_command_seq names.
  [[nodiscard]] std::uint32_t command_of_wire(std::uint16_t wire_sequence) const noexcept;

  struct Sent {
    std::uint16_t wire = 0;
    std::uint32_t command = 0;
  };
  static constexpr std::size_t kSentKept = 32;

  SerialLinkConfig config_;
  SerialPort port_;
  std::array<Sent, kSentKept> sent_{};  ///< the commands written last, a ring
  std::size_t sent_next_ = 0;
  protocol::HostSession session_;
  std::array<std::uint8_t, 256> rx_{};
  std::size_t rx_len_ = 0;
  std::size_t rx_pos_ = 0;
  std::int64_t last_attempt_ns_ = 0;
  std::string last_error_;
  bool ever_connected_ = false;
  bool refused_ = false;          ///< the last handshake refused the board
  bool last_word_armed_ = false;  ///< this link's zero command is rt::LastWord's
  BoardClockMap clock_map_;
  std::uint32_t clock_boot_id_ = 0;  ///< the boot and epoch clock_map_ was seeded in
  std::uint32_t clock_epoch_ = 0;
  /// When the last read returned, and when the one before it did: the bytes being decoded
  /// landed after `landed_after_ns_` (the seed of the clock map after a reset).
  std::int64_t read_return_ns_ = 0;
  std::int64_t landed_after_ns_ = 0;
  std::atomic<std::int64_t> last_report_ns_{0};
  std::atomic<std::uint64_t> frames_ok_{0}, crc_{0}, cobs_{0}, gaps_{0}, oversize_{0},
      bad_length_{0}, reconnects_{0}, commands_{0}, dropped_{0}, restarts_{0}, requests_{0},
      foreign_{0}, malformed_{0}, expired_{0}, stale_zeroed_{0}, implausible_{0}, rate_warnings_{0};
};

}  // namespace ddmr::hal
