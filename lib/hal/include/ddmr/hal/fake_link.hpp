#pragma once

// A scripted RobotLink for tests: frames are handed in with push_frame(), commands are
// recorded, and open() can be told to fail. Single-threaded use (the test and the I/O
// worker take turns), except that written commands may be read after the worker stopped.

#include <deque>
#include <string>
#include <vector>

#include "ddmr/hal/robot_link.hpp"
#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::hal {

class FakeLink final : public RobotLink {
 public:
  void push_frame(const SensorFrame& f) { frames_.push_back(f); }
  void fail_open(std::string why) { open_error_ = std::move(why); }

  bool open(std::string& error) override {
    if (!open_error_.empty()) {
      error = open_error_;
      return false;
    }
    open_ = true;
    return true;
  }
  bool read_sensor(SensorFrame& frame, std::int64_t timeout_ns) override {
    if (frames_.empty()) {
      rt::sleep_until_ns(rt::monotonic_ns() + timeout_ns);
      return false;
    }
    frame = frames_.front();
    frames_.pop_front();
    frame.host_receive_ns = rt::monotonic_ns();
    last_frame_ns_ = frame.host_receive_ns;
    ++counters_.frames_ok;
    return true;
  }
  bool write_command(const WheelCommand& command) override {
    commands_.push_back(command);
    ++counters_.commands_sent;
    return open_;
  }
  [[nodiscard]] LinkHealth health(std::int64_t now_ns) const noexcept override {
    return health_from_last_frame(last_frame_ns_, now_ns, {});
  }
  [[nodiscard]] LinkCounters counters() const noexcept override { return counters_; }
  [[nodiscard]] LinkStatus status(std::int64_t now_ns) const noexcept override {
    LinkStatus s;
    s.taken_ns = now_ns;
    s.health = health(now_ns);
    s.state = open_ ? LinkState::kActive : LinkState::kConnecting;
    s.counters = counters_;
    return s;
  }
  void close() override { open_ = false; }
  [[nodiscard]] std::string_view name() const noexcept override { return "fake"; }

  [[nodiscard]] const std::vector<WheelCommand>& commands() const { return commands_; }
  [[nodiscard]] bool is_open() const { return open_; }

 private:
  std::deque<SensorFrame> frames_;
  std::vector<WheelCommand> commands_;
  std::string open_error_;
  LinkCounters counters_;
  std::int64_t last_frame_ns_ = 0;
  bool open_ = false;
};

}  // namespace ddmr::hal
