#include "ddmr/hal/serial_link.hpp"

#include <cmath>

#include "ddmr/protocol/messages.hpp"
#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::hal {
namespace {

void bump(std::atomic<std::uint64_t>& a, std::uint64_t by = 1) {
  a.store(a.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}

std::int32_t to_mrad(double rad_s) {
  const double m = std::round(rad_s * 1000.0);
  return static_cast<std::int32_t>(std::fmax(-2e9, std::fmin(2e9, m)));
}

}  // namespace

bool SerialLink::open(std::string& error) {
  if (!connect(error)) {
    last_error_ = error;
    return false;
  }
  return true;
}

bool SerialLink::connect(std::string& error) {
  last_attempt_ns_ = rt::monotonic_ns();
  if (!port_.open(config_.device, config_.baud, error)) {
    return false;
  }
  decoder_.reset();
  rx_len_ = rx_pos_ = 0;
  if (!handshake(error)) {
    port_.close();
    return false;
  }
  if (ever_connected_) {
    bump(reconnects_);
  }
  ever_connected_ = true;
  return true;
}

bool SerialLink::handshake(std::string& error) {
  handshaken_ = false;
  const std::int64_t deadline = rt::monotonic_ns() + config_.hello_timeout_ns;
  std::int64_t next_request = 0;
  while (rt::monotonic_ns() < deadline) {
    const std::int64_t now = rt::monotonic_ns();
    if (now >= next_request) {
      (void)send(protocol::kMsgHelloRequest, tx_sequence_++, nullptr, 0);
      next_request = now + config_.hello_retry_ns;
    }
    std::uint8_t buf[256];
    const ssize_t n = port_.read_some(buf, sizeof buf, 20'000'000);
    if (n < 0) {
      error = config_.device + ": the device went away during the handshake";
      return false;
    }
    for (ssize_t i = 0; i < n; ++i) {
      const protocol::DecodeResult r = decoder_.feed(buf[i]);
      if (r != protocol::kDecodeFrame || decoder_.frame().type != protocol::kMsgHello) {
        continue;
      }
      const protocol::Frame& f = decoder_.frame();
      protocol::HelloMsg hello{};
      if (!protocol::unpack_hello(f.payload, f.length, &hello)) {
        continue;
      }
      if (hello.protocol_version != protocol::kProtocolVersion ||
          f.version != protocol::kProtocolVersion) {
        error = config_.device + ": firmware speaks protocol " +
                std::to_string(static_cast<int>(hello.protocol_version)) + ", this host speaks " +
                std::to_string(static_cast<int>(protocol::kProtocolVersion)) +
                "; flash the firmware built from this tree (make -C firmware flash)";
        return false;
      }
      // The rest of the buffer may hold reports already: keep it for read_sensor().
      rx_len_ = static_cast<std::size_t>(n);
      rx_pos_ = static_cast<std::size_t>(i) + 1;
      std::copy(buf, buf + n, rx_.begin());
      handshaken_ = true;
      begin_session();
      return true;
    }
  }
  error = config_.device + ": no HELLO from the board within " +
          std::to_string(config_.hello_timeout_ns / 1'000'000) +
          " ms (wrong port, or no ddmr firmware?)";
  return false;
}

void SerialLink::begin_session() {
  need_handshake_ = false;
  ++session_;
  have_rx_sequence_ = false;
  mcu_us_high_ = 0;
  last_mcu_us_ = 0;
  left_ext_ = right_ext_ = 0;
  last_left_ = last_right_ = 0;
}

void SerialLink::disconnect(const std::string& why) {
  last_error_ = why;
  port_.close();
  handshaken_ = false;
}

bool SerialLink::send(std::uint8_t type, std::uint16_t sequence, const std::uint8_t* payload,
                      std::uint8_t length) {
  std::uint8_t wire[protocol::kMaxWireFrame];
  const std::size_t n = protocol::encode_frame(type, sequence, payload, length, wire, sizeof wire);
  return n > 0 && port_.write_all(wire, n, config_.write_timeout_ns);
}

SerialLink::Event SerialLink::process(const protocol::Frame& f, SensorFrame* out) {
  if (have_rx_sequence_) {
    const auto expected = static_cast<std::uint16_t>(rx_sequence_ + 1);
    if (f.sequence != expected) {
      bump(gaps_, static_cast<std::uint16_t>(f.sequence - expected));
    }
  }
  have_rx_sequence_ = true;
  rx_sequence_ = f.sequence;
  if (f.version != protocol::kProtocolVersion) {
    return Event::kNone;
  }
  switch (f.type) {
    case protocol::kMsgHello:
      return Event::kHello;
    case protocol::kMsgStatus: {
      protocol::StatusMsg s{};
      if (protocol::unpack_status(f.payload, f.length, &s)) {
        board_status_ = s.status;
      }
      return Event::kNone;
    }
    case protocol::kMsgSensorReport: {
      protocol::SensorReportMsg r{};
      if (!protocol::unpack_sensor_report(f.payload, f.length, &r) || need_handshake_) {
        return Event::kNone;
      }
      // Unwrap the 32-bit microsecond clock and extend the counts across an i32 wrap.
      if (r.mcu_time_us < last_mcu_us_) {
        mcu_us_high_ += 1ull << 32;
      }
      last_mcu_us_ = r.mcu_time_us;
      left_ext_ += static_cast<std::int32_t>(static_cast<std::uint32_t>(r.left_counts) -
                                             static_cast<std::uint32_t>(last_left_));
      right_ext_ += static_cast<std::int32_t>(static_cast<std::uint32_t>(r.right_counts) -
                                              static_cast<std::uint32_t>(last_right_));
      last_left_ = r.left_counts;
      last_right_ = r.right_counts;
      *out = {};
      out->sequence = f.sequence;
      out->mcu_time_us = mcu_us_high_ + r.mcu_time_us;
      out->left_counts = left_ext_;
      out->right_counts = right_ext_;
      out->imu_yaw_rad = static_cast<double>(r.imu_yaw_urad) * 1e-6;
      out->imu_yaw_rate_rad_s = static_cast<double>(r.imu_yaw_rate_urad_s) * 1e-6;
      out->status = r.status;
      out->last_command_sequence = r.last_command_seq;
      out->session = session_;
      out->host_receive_ns = rt::monotonic_ns();
      board_status_ = r.status;
      return Event::kSensor;
    }
    default:
      return Event::kNone;
  }
}

bool SerialLink::read_sensor(SensorFrame& frame, std::int64_t timeout_ns) {
  const std::int64_t deadline = rt::monotonic_ns() + timeout_ns;
  if (!port_.is_open() || !handshaken_) {
    const std::int64_t now = rt::monotonic_ns();
    if (now - last_attempt_ns_ >= config_.reconnect_interval_ns) {
      std::string error;
      if (!connect(error)) {
        last_error_ = error;
      }
    }
    if (!port_.is_open()) {
      rt::sleep_until_ns(deadline);
      return false;
    }
  }
  // A stream that went quiet past the loss threshold needs a fresh handshake before its
  // reports count again. It is done without blocking, so that the zero commands the
  // controller sends meanwhile still go out.
  const std::int64_t now = rt::monotonic_ns();
  const std::int64_t last = last_frame_ns_.load(std::memory_order_relaxed);
  if (!need_handshake_ && last != 0 && now - last >= config_.health.lost_after_ns) {
    need_handshake_ = true;
    next_hello_request_ns_ = now;
  }
  if (need_handshake_ && now >= next_hello_request_ns_) {
    (void)send(protocol::kMsgHelloRequest, tx_sequence_++, nullptr, 0);
    next_hello_request_ns_ = now + config_.hello_retry_ns;
  }
  for (;;) {
    while (rx_pos_ < rx_len_) {
      const protocol::DecodeResult r = decoder_.feed(rx_[rx_pos_++]);
      if (r != protocol::kDecodeFrame) {
        continue;
      }
      const Event e = process(decoder_.frame(), &frame);
      if (e == Event::kSensor) {
        last_frame_ns_.store(frame.host_receive_ns, std::memory_order_relaxed);
        bump(frames_ok_);
        return true;
      }
      if (e == Event::kHello) {
        // A HELLO: the answer to our request after a stall, or the board reset on its own.
        // Either way a new session starts; after a reset the counters restarted.
        begin_session();
      }
    }
    const std::int64_t left = deadline - rt::monotonic_ns();
    if (left <= 0) {
      return false;
    }
    const ssize_t n = port_.read_some(rx_.data(), rx_.size(), left);
    if (n < 0) {
      disconnect(config_.device + ": the device went away");
      return false;
    }
    rx_len_ = static_cast<std::size_t>(n);
    rx_pos_ = 0;
    const auto& c = decoder_.counters();
    crc_.store(c.crc_errors, std::memory_order_relaxed);
    cobs_.store(c.cobs_errors, std::memory_order_relaxed);
    oversize_.store(c.oversize, std::memory_order_relaxed);
    if (n == 0) {
      return false;
    }
  }
}

bool SerialLink::write_command(const WheelCommand& command) {
  if (!port_.is_open() || !handshaken_) {
    return false;
  }
  protocol::WheelCommandMsg m{to_mrad(command.left_rad_s), to_mrad(command.right_rad_s)};
  std::uint8_t payload[protocol::kWheelCommandBytes];
  const std::uint8_t n = protocol::pack_wheel_command(m, payload);
  if (!send(protocol::kMsgWheelCommand, static_cast<std::uint16_t>(command.sequence), payload, n)) {
    return false;
  }
  bump(commands_);
  return true;
}

LinkHealth SerialLink::health(std::int64_t now_ns) const noexcept {
  return health_from_last_frame(last_frame_ns_.load(std::memory_order_relaxed), now_ns,
                                config_.health);
}

LinkCounters SerialLink::counters() const noexcept {
  LinkCounters c;
  c.frames_ok = frames_ok_.load(std::memory_order_relaxed);
  c.crc_errors = crc_.load(std::memory_order_relaxed);
  c.cobs_errors = cobs_.load(std::memory_order_relaxed);
  c.sequence_gaps = gaps_.load(std::memory_order_relaxed);
  c.oversize_frames = oversize_.load(std::memory_order_relaxed);
  c.reconnects = reconnects_.load(std::memory_order_relaxed);
  c.commands_sent = commands_.load(std::memory_order_relaxed);
  return c;
}

void SerialLink::close() {
  if (port_.is_open() && handshaken_) {
    WheelCommand zero;
    zero.sequence = 0;
    (void)write_command(zero);
  }
  port_.close();
  handshaken_ = false;
}

}  // namespace ddmr::hal
