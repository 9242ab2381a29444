#include "ddmr/hal/serial_link.hpp"

#include <algorithm>
#include <cmath>

#include "ddmr/rt/last_word.hpp"
#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::hal {
namespace {

void set(std::atomic<std::uint64_t>& a, std::uint64_t v) {
  a.store(v, std::memory_order_relaxed);
}

std::int32_t to_mrad(double rad_s) {
  const double m = std::round(rad_s * 1000.0);
  return static_cast<std::int32_t>(std::fmax(-2e9, std::fmin(2e9, m)));
}

protocol::HostSessionConfig session_config(const SerialLinkConfig& c) {
  protocol::HostSessionConfig s = c.session;
  if (c.require_imu) {
    s.required_capabilities =
        static_cast<std::uint16_t>(s.required_capabilities | protocol::kCapImu);
  }
  return s;
}

/// The least time from the board's sampling to the host's decoding of a report: its
/// shortest frame on the wire (header, payload, CRC, one COBS code byte and the delimiter)
/// at 10 bits a byte (8N1). 3.2 ms at 115 200 baud.
std::int64_t report_wire_ns(int baud) {
  constexpr int kBytes =
      protocol::kHeaderBytes + protocol::kSensorReportBytes + protocol::kCrcBytes + 2;
  return baud > 0 ? static_cast<std::int64_t>(kBytes) * 10 * 1'000'000'000 / baud : 0;
}

}  // namespace

SerialLink::SerialLink(const SerialLinkConfig& config)
    : config_(config), session_(session_config(config)), clock_map_(report_wire_ns(config.baud)) {}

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
  rx_len_ = rx_pos_ = 0;
  session_.on_port_opened(rt::monotonic_ns());
  read_return_ns_ = rt::monotonic_ns();
  clock_map_.reset();  // opening the port resets the board (DTR): its clock starts again
  sent_next_ = 0;      // the session numbers its frames from 0 again: old ones would alias
  // Wait for the HELLO: the board sends one after its bootloader, and answers requests.
  const std::int64_t deadline = rt::monotonic_ns() + config_.hello_timeout_ns;
  while (rt::monotonic_ns() < deadline) {
    flush_session_output(rt::monotonic_ns());
    std::uint8_t buf[256];
    const ssize_t n = port_.read_some(buf, sizeof buf, 20'000'000);
    if (n < 0) {
      error = config_.device + ": the device went away during the handshake";
      close_port();
      return false;
    }
    const std::int64_t now = rt::monotonic_ns();
    note_read(now);
    for (ssize_t i = 0; i < n; ++i) {
      const protocol::SessionEvent e = session_.feed(buf[i], now);
      if (e == protocol::SessionEvent::kRefused) {
        // Kept past the close: a board refused on a reconnect is still refused (the run
        // faults), not merely "connecting".
        error = config_.device + ": " + session_.refusal();
        refused_ = true;
        publish_counters();
        close_port();
        return false;
      }
      if (e == protocol::SessionEvent::kHello) {
        // The rest of the buffer may hold reports already: keep it for read_sensor().
        std::copy(buf + i + 1, buf + n, rx_.begin());
        rx_len_ = static_cast<std::size_t>(n - i - 1);
        rx_pos_ = 0;
        refused_ = false;
        if (ever_connected_) {
          reconnects_.fetch_add(1, std::memory_order_relaxed);
        }
        ever_connected_ = true;
        publish_counters();
        arm_last_word();
        return true;
      }
    }
  }
  error = config_.device + ": no HELLO from the board within " +
          std::to_string(config_.hello_timeout_ns / 1'000'000) +
          " ms (wrong port, or no ddmr firmware?)";
  close_port();
  return false;
}

void SerialLink::disconnect(const std::string& why) {
  last_error_ = why;
  close_port();
}

void SerialLink::arm_last_word() noexcept {
  // A delimiter first: if the crash cut a frame of ours short on the line, the zero
  // command is not glued to its remains (COBS resyncs at the 0x00) and still decodes.
  std::uint8_t word[1 + protocol::kMaxWireFrame];
  word[0] = 0;
  const std::size_t n =
      port_.is_open() ? session_.preview_command(0, 0, word + 1, sizeof word - 1) : 0;
  if (n == 0) {
    if (last_word_armed_) {
      rt::LastWord::clear();
      last_word_armed_ = false;
    }
    return;
  }
  last_word_armed_ = rt::LastWord::publish(port_.fd(), word, n + 1);
}

void SerialLink::close_port() noexcept {
  // What the line did since the last report (a failed handshake's errors and requests, the
  // bytes before an unplug) is counted, not lost with the port.
  publish_counters();
  // Before the descriptor goes: its number may be reused by the next file opened.
  if (last_word_armed_) {
    rt::LastWord::clear();
    last_word_armed_ = false;
  }
  port_.close();
}

void SerialLink::flush_session_output(std::int64_t now_ns) {
  std::uint8_t wire[protocol::kMaxWireFrame];
  const std::size_t n = session_.poll(now_ns, wire, sizeof wire);
  if (n > 0 && !rt::LastWord::fired()) {
    (void)port_.write_all(wire, n, config_.write_timeout_ns);
  }
  if (n > 0) {
    arm_last_word();  // the request used up a sequence number
  }
}

void SerialLink::publish_counters() noexcept {
  const protocol::DecoderCounters& d = session_.decoder_counters();
  const protocol::SessionCounters& s = session_.counters();
  set(frames_ok_, s.reports);
  set(crc_, d.crc_errors);
  set(cobs_, d.cobs_errors);
  set(oversize_, d.oversize);
  set(bad_length_, d.bad_length);
  set(gaps_, s.sequence_gaps);
  set(dropped_, s.dropped_reports);
  set(restarts_, s.board_restarts);
  set(requests_, s.hello_requests);
  set(foreign_, s.foreign_frames);
  set(malformed_, s.malformed);
  set(expired_, s.commands_expired);
  set(implausible_, s.implausible_counts);
  set(rate_warnings_, s.report_rate_warnings);
}

void SerialLink::note_read(std::int64_t now_ns) noexcept {
  // The bytes this read returned landed after the previous read returned: a host that stalled
  // between the two reads gets the whole stall as their earliest age (board_clock_map.hpp).
  landed_after_ns_ = read_return_ns_;
  read_return_ns_ = now_ns;
}

bool SerialLink::drain(SensorFrame& frame) {
  while (rx_pos_ < rx_len_) {
    const std::int64_t now = rt::monotonic_ns();
    const protocol::SessionEvent e = session_.feed(rx_[rx_pos_++], now);
    if (e == protocol::SessionEvent::kRefused) {
      last_error_ = session_.refusal();
    }
    if (e == protocol::SessionEvent::kRefused || e == protocol::SessionEvent::kHello ||
        e == protocol::SessionEvent::kDropped) {
      arm_last_word();  // whether a command may go out can have changed
    }
    if (e != protocol::SessionEvent::kReport) {
      continue;
    }
    const protocol::BoardReport& r = session_.report();
    frame = {};
    frame.sequence = r.sequence;
    frame.mcu_time_us = r.mcu_time_us;
    frame.left_counts = r.left_counts;
    frame.right_counts = r.right_counts;
    frame.imu_yaw_rad = static_cast<double>(r.imu_yaw_urad) * 1e-6;
    frame.imu_yaw_rate_rad_s = static_cast<double>(r.imu_yaw_rate_urad_s) * 1e-6;
    frame.status = r.status;
    frame.last_command_sequence = command_of_wire(r.last_command_seq);
    frame.odometry_epoch = r.odometry_epoch;
    frame.host_receive_ns = now;
    frame.board_sample_host_ns = board_sample_host_ns(r.mcu_time_us, now);
    last_report_ns_.store(now, std::memory_order_relaxed);
    return true;
  }
  return false;
}

std::uint32_t SerialLink::command_of_wire(std::uint16_t wire_sequence) const noexcept {
  // The board echoes the frame's sequence, the host's frame counter (HELLO_REQUESTs use it
  // too); the host's own command numbering is what the run matches (CommandLatency).
  for (std::size_t i = 1; i <= std::min(sent_next_, kSentKept); ++i) {
    const Sent& s = sent_[(sent_next_ - i) % kSentKept];
    if (s.wire == wire_sequence) {
      return s.command;
    }
  }
  return 0;
}

std::int64_t SerialLink::board_sample_host_ns(std::uint64_t mcu_time_us,
                                              std::int64_t receive_ns) noexcept {
  // The session's clock is continuous across a restart, but its new base is placed by the
  // host's receive times: the map starts again on the new boot's first report.
  const std::uint32_t boot = session_.hello().boot_id;
  const std::uint32_t epoch = session_.odometry_epoch();
  if (boot != clock_boot_id_ || epoch != clock_epoch_) {
    clock_map_.reset();
    clock_boot_id_ = boot;
    clock_epoch_ = epoch;
  }
  return clock_map_.observe(mcu_time_us, receive_ns, landed_after_ns_);
}

bool SerialLink::read_sensor(SensorFrame& frame, std::int64_t timeout_ns) {
  const std::int64_t deadline = rt::monotonic_ns() + timeout_ns;
  if (!port_.is_open()) {
    const std::int64_t now = rt::monotonic_ns();
    const std::int64_t last_report = last_report_ns_.load(std::memory_order_relaxed);
    if (now - last_attempt_ns_ >= config_.reconnect_interval_ns &&
        (last_report == 0 || now - last_report >= config_.reopen_after_report_ns)) {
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
  for (;;) {
    const bool got = drain(frame);
    flush_session_output(rt::monotonic_ns());
    if (got) {
      publish_counters();
      return true;
    }
    const std::int64_t left = deadline - rt::monotonic_ns();
    if (left <= 0) {
      publish_counters();
      return false;
    }
    const ssize_t n = port_.read_some(rx_.data(), rx_.size(), left);
    note_read(rt::monotonic_ns());
    if (n < 0) {
      disconnect(config_.device + ": the device went away");
      return false;
    }
    rx_len_ = static_cast<std::size_t>(n);
    rx_pos_ = 0;
    if (n == 0) {
      publish_counters();
      return false;
    }
  }
}

bool SerialLink::write_command(const WheelCommand& command) {
  // After a fatal signal's last word nothing more goes out: a command written meanwhile by
  // this thread would land after the zero.
  if (!port_.is_open() || rt::LastWord::fired()) {
    return false;
  }
  // Held up past its report's validity (the host descheduled between the command and its
  // write): a zero command goes out in its place.
  const bool stale = command.valid_until_ns != 0 && rt::monotonic_ns() >= command.valid_until_ns;
  std::uint8_t wire[protocol::kMaxWireFrame];
  const std::uint16_t wire_sequence = session_.next_tx_sequence();
  const std::size_t n =
      session_.encode_command(stale ? 0 : to_mrad(command.left_rad_s),
                              stale ? 0 : to_mrad(command.right_rad_s), wire, sizeof wire);
  if (n > 0) {
    arm_last_word();  // the next sequence number, whether or not this write goes through
  }
  if (n == 0 || rt::LastWord::fired() || !port_.write_all(wire, n, config_.write_timeout_ns)) {
    return false;
  }
  commands_.fetch_add(1, std::memory_order_relaxed);
  sent_[sent_next_ % kSentKept] = {wire_sequence, command.sequence};
  ++sent_next_;
  if (stale) {
    stale_zeroed_.fetch_add(1, std::memory_order_relaxed);
  }
  return true;
}

LinkCounters SerialLink::counters() const noexcept {
  LinkCounters c;
  c.frames_ok = frames_ok_.load(std::memory_order_relaxed);
  c.crc_errors = crc_.load(std::memory_order_relaxed);
  c.cobs_errors = cobs_.load(std::memory_order_relaxed);
  c.sequence_gaps = gaps_.load(std::memory_order_relaxed);
  c.oversize_frames = oversize_.load(std::memory_order_relaxed);
  c.bad_length = bad_length_.load(std::memory_order_relaxed);
  c.reconnects = reconnects_.load(std::memory_order_relaxed);
  c.commands_sent = commands_.load(std::memory_order_relaxed);
  c.dropped_reports = dropped_.load(std::memory_order_relaxed);
  c.board_restarts = restarts_.load(std::memory_order_relaxed);
  c.hello_requests = requests_.load(std::memory_order_relaxed);
  c.foreign_frames = foreign_.load(std::memory_order_relaxed);
  c.malformed = malformed_.load(std::memory_order_relaxed);
  c.commands_expired = expired_.load(std::memory_order_relaxed);
  c.stale_commands_zeroed = stale_zeroed_.load(std::memory_order_relaxed);
  c.implausible_counts = implausible_.load(std::memory_order_relaxed);
  c.report_rate_warnings = rate_warnings_.load(std::memory_order_relaxed);
  return c;
}

LinkStatus SerialLink::status(std::int64_t now_ns) const noexcept {
  LinkStatus s;
  s.taken_ns = now_ns;
  s.counters = counters();
  if (!port_.is_open()) {
    s.state = refused_ ? LinkState::kRefused : LinkState::kConnecting;
  } else {
    switch (session_.state()) {
      case protocol::SessionState::kAwaitingHello:
        s.state = LinkState::kAwaitingHello;
        break;
      case protocol::SessionState::kActive:
        s.state = LinkState::kActive;
        break;
      case protocol::SessionState::kRefused:
        s.state = LinkState::kRefused;
        break;
    }
  }
  s.has_board = session_.has_board();
  const protocol::HelloMsg& h = session_.hello();
  s.firmware_major = h.firmware_major;
  s.firmware_minor = h.firmware_minor;
  s.boot_id = h.boot_id;
  s.count_epoch = h.count_epoch;
  s.reset_cause = h.reset_cause;
  s.board_status = session_.board_status();
  s.board_fault = session_.board_fault();
  s.odometry_epoch = session_.odometry_epoch();
  set_text(s.last_error, session_.state() == protocol::SessionState::kRefused
                             ? session_.refusal()
                             : last_error_.c_str());
  set_text(s.last_event, session_.last_event());
  set_text(s.odometry_break, session_.odometry_break());
  return s;
}

void SerialLink::close() {
  if (port_.is_open()) {
    WheelCommand zero;
    (void)write_command(zero);
  }
  close_port();
}

}  // namespace ddmr::hal
