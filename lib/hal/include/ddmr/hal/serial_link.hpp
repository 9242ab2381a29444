#pragma once

// The serial backend of the HAL: the real Arduino Mega 2560 over USB serial, speaking
// docs/protocol.md. It handshakes (HELLO, version check), decodes and counts frames,
// judges health by frame age, and survives unplug/replug: on a hang-up it closes the port
// and reopens the same path (a /dev/serial/by-id/ link) until the board answers again.
// Sensor frames resume only after a fresh handshake. I/O thread only.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "ddmr/hal/robot_link.hpp"
#include "ddmr/hal/serial_port.hpp"
#include "ddmr/protocol/frame.hpp"

namespace ddmr::hal {

struct SerialLinkConfig {
  std::string device;  ///< e.g. /dev/serial/by-id/usb-Arduino...
  int baud = 115200;
  std::int64_t hello_timeout_ns = 2'500'000'000;  ///< the Mega's bootloader takes ~1 s
  std::int64_t hello_retry_ns = 200'000'000;
  std::int64_t reconnect_interval_ns = 200'000'000;
  std::int64_t write_timeout_ns = 5'000'000;
  LinkHealthThresholds health;
};

class SerialLink final : public RobotLink {
 public:
  explicit SerialLink(const SerialLinkConfig& config) : config_(config) {}
  ~SerialLink() override { close(); }

  /// Opens and handshakes. A protocol mismatch is refused:
  /// "firmware speaks protocol 2, this host speaks 1".
  bool open(std::string& error) override;
  bool read_sensor(SensorFrame& frame, std::int64_t timeout_ns) override;
  bool write_command(const WheelCommand& command) override;
  [[nodiscard]] LinkHealth health(std::int64_t now_ns) const noexcept override;
  [[nodiscard]] LinkCounters counters() const noexcept override;
  void close() override;
  [[nodiscard]] std::string_view name() const noexcept override { return "serial"; }

  /// The last error (open failure, version mismatch, hang-up), for the status line.
  [[nodiscard]] const std::string& last_error() const noexcept { return last_error_; }
  [[nodiscard]] bool connected() const noexcept { return port_.is_open() && handshaken_; }
  [[nodiscard]] std::uint16_t board_status() const noexcept { return board_status_; }

 private:
  enum class Event { kNone, kSensor, kHello, kError };
  bool connect(std::string& error);
  bool handshake(std::string& error);
  void disconnect(const std::string& why);
  /// A HELLO arrived: a new session (the board's clock and counters may have restarted).
  void begin_session();
  Event process(const protocol::Frame& f, SensorFrame* out);
  bool send(std::uint8_t type, std::uint16_t sequence, const std::uint8_t* payload,
            std::uint8_t length);

  SerialLinkConfig config_;
  SerialPort port_;
  protocol::FrameDecoder decoder_;
  std::array<std::uint8_t, 256> rx_{};
  std::size_t rx_len_ = 0;
  std::size_t rx_pos_ = 0;
  bool handshaken_ = false;
  bool need_handshake_ = false;
  std::uint32_t session_ = 0;
  std::uint16_t tx_sequence_ = 0;
  bool have_rx_sequence_ = false;
  std::uint16_t rx_sequence_ = 0;
  std::int64_t last_attempt_ns_ = 0;
  std::int64_t next_hello_request_ns_ = 0;
  std::uint32_t last_mcu_us_ = 0;
  std::uint64_t mcu_us_high_ = 0;
  std::int32_t last_left_ = 0, last_right_ = 0;
  std::int64_t left_ext_ = 0, right_ext_ = 0;
  std::uint16_t board_status_ = 0;
  std::string last_error_;
  std::atomic<std::int64_t> last_frame_ns_{0};
  std::atomic<std::uint64_t> frames_ok_{0}, crc_{0}, cobs_{0}, gaps_{0}, oversize_{0},
      reconnects_{0}, commands_{0};
  bool ever_connected_ = false;
};

}  // namespace ddmr::hal
