#include "ddmr/runtime/io_worker.hpp"

#include <cstring>
#include <thread>

#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::runtime {

void IoWorker::send_pending() {
  // Only the newest: commands are absolute wheel speeds, so older ones are obsolete. After
  // the I/O thread was held up (a reconnect blocks for seconds) this sends one frame instead
  // of a queue's worth of stale zeros that would hold the line for hundreds of ms.
  hal::WheelCommand c;
  if (commands_.pop_latest(c) == 0) {
    return;
  }
  last_sequence_ = c.sequence;
  if (!link_.write_command(c)) {
    write_failures_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (config_.command_latency != nullptr) {
    config_.command_latency->on_written(c, rt::monotonic_ns());
  }
  if (config_.report_to_command != nullptr && c.sensor_receive_ns != 0 &&
      c.sensor_receive_ns != last_answered_ns_) {
    config_.report_to_command->record_ns(rt::monotonic_ns() - c.sensor_receive_ns);
    last_answered_ns_ = c.sensor_receive_ns;
  }
}

void IoWorker::wait_for_command(std::int64_t deadline_ns) const {
  // A spin rather than a second futex: waking this thread would be a system call on the
  // control thread, and a second wake-up latency on the command's way out. yield() lets a
  // control thread of normal priority (real time refused) run on this CPU meanwhile.
  while (commands_.size_approx() == 0 && rt::monotonic_ns() < deadline_ns) {
    std::this_thread::yield();
  }
}

void IoWorker::publish_status(bool force) {
  const std::int64_t now = rt::monotonic_ns();
  const hal::LinkStatus s = link_.status(now);
  if (refused_ != nullptr && s.state == hal::LinkState::kRefused) {
    refused_->store(true, std::memory_order_relaxed);
  }
  if (status_ == nullptr) {
    return;
  }
  // What says why a link is held or a run stopped goes out at once; counters can wait for
  // the period.
  const bool changed = s.state != last_status_.state || s.boot_id != last_status_.boot_id ||
                       s.odometry_epoch != last_status_.odometry_epoch ||
                       std::strcmp(s.last_error, last_status_.last_error) != 0 ||
                       std::strcmp(s.last_event, last_status_.last_event) != 0 ||
                       std::strcmp(s.odometry_break, last_status_.odometry_break) != 0;
  if (force || changed || now >= next_status_ns_) {
    // A full queue is counted in its drops; the change is then tried again next time.
    if (status_->try_push(s)) {
      last_status_ = s;
      next_status_ns_ = now + config_.status_period_ns;
    }
  }
}

void IoWorker::run(const std::atomic<bool>& stop) {
  SensorSample sample;
  publish_status(true);
  while (!stop.load(std::memory_order_acquire)) {
    if (link_.read_sensor(sample.frame, config_.read_timeout_ns)) {
      sample.truth = {};
      (void)link_.read_ground_truth(sample.truth);  // a real board leaves it invalid
      if (config_.command_latency != nullptr) {
        config_.command_latency->on_report(sample.frame);
      }
      // The status first: what this frame reveals (a break in the board's counts) is then
      // on its way to telemetry before the control thread can act on it and end the run.
      publish_status(false);
      frames_.fetch_add(1, std::memory_order_relaxed);
      if (sensors_.try_push(sample) && config_.release != nullptr) {  // full: counted drops
        const std::int64_t now = rt::monotonic_ns();
        config_.release->notify(now);
        wait_for_command(now + config_.command_wait_ns);
      }
    }
    send_pending();
    publish_status(false);
  }
  send_pending();
  hal::WheelCommand zero;
  zero.sequence = last_sequence_ + 1;
  (void)link_.write_command(zero);
  publish_status(true);
}

}  // namespace ddmr::runtime
