#pragma once

// A periodic loop on clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), measured as
// cyclictest measures: every cycle records its wake-up latency (actual minus planned wake)
// and its execution time into fixed 1 us histograms, and counts overruns.
//
// run_triggered() is the same loop released by an event instead (a sensor report, as PX4
// runs its rate controller on the gyro): each notify of a WakeSignal releases a cycle, and
// the timer becomes a watchdog that releases one when no event came within watchdog_ns of
// the last release, then one every period, in phase, until events come again.

#include <atomic>
#include <cstdint>

#include "ddmr/rt/latency_histogram.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/rt/wake_signal.hpp"

namespace ddmr::rt {

enum class OverrunPolicy {
  /// Skip the release times that have passed and wake at the next one in phase:
  /// wake times stay start + k * period.
  kSkipKeepPhase,
  /// Run the missed cycles back to back until the loop is on time again.
  kCatchUp,
};

struct PeriodicLoopConfig {
  std::int64_t period_ns = 10'000'000;
  OverrunPolicy overrun_policy = OverrunPolicy::kSkipKeepPhase;
  std::size_t histogram_buckets_us = 10000;
};

struct CycleInfo {
  std::uint64_t index = 0;         ///< 0 for the first cycle
  std::int64_t planned_ns = 0;     ///< release time (run_triggered: the event's stamp)
  std::int64_t woke_ns = 0;        ///< actual wake-up
  std::int64_t since_last_ns = 0;  ///< woke_ns minus the previous cycle's (period on cycle 0)
  bool triggered = false;          ///< released by an event; false: by the timer (watchdog)
};

class PeriodicLoop {
 public:
  /// Allocates the histograms. Not real-time safe.
  explicit PeriodicLoop(const PeriodicLoopConfig& config);

  /// Runs `cycle(const CycleInfo&) -> bool` every period until it returns false or `stop`
  /// becomes true. The first release is one period after the call. Real-time safe as long
  /// as `cycle` is: the loop itself only reads the clock, sleeps and records.
  template <typename Cycle>
  void run(Cycle&& cycle, const std::atomic<bool>& stop) {
    std::int64_t next = monotonic_ns() + config_.period_ns;
    std::int64_t previous_wake = next - config_.period_ns;
    for (std::uint64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
      sleep_until_ns(next);
      const std::int64_t woke = monotonic_ns();
      wake_latency_.record_ns(woke - next);
      const CycleInfo info{k, next, woke, woke - previous_wake};
      previous_wake = woke;
      const bool keep_going = cycle(info);
      const std::int64_t done = monotonic_ns();
      record_cycle(k, woke, done);
      next = next_release(next, done);
      if (!keep_going) {
        break;
      }
    }
  }

  /// Runs `cycle(const CycleInfo&) -> bool` once per event: when `signal` was notified and
  /// `ready()` holds (the event's data is there: a notify whose data an earlier cycle already
  /// took releases nothing). Releases are at least `min_interval_ns` apart: an event sooner
  /// than that after the last release waits until then, and the events that come meanwhile
  /// join it (a burst, such as the reports buffered while the host was held up, releases two
  /// cycles, not one per report a fraction of a period apart). When no event comes within
  /// `watchdog_ns` of the last release, the timer releases the cycle (CycleInfo::triggered
  /// false), and again every period after it, in phase, until an event comes. Before the
  /// first event the first timer release is `watchdog_ns` after the call. Stops as run()
  /// does; `stop` is looked at on every release, so within watchdog_ns. The wake-up latency
  /// recorded is the wake-up minus the newest event's stamp (WakeSignal::notify), or minus
  /// the timer's release. Real-time safe as long as `cycle` and `ready` are: the loop reads
  /// the clock, waits on the futex (its only system call) and records.
  template <typename Ready, typename Cycle>
  void run_triggered(WakeSignal& signal, std::int64_t watchdog_ns, std::int64_t min_interval_ns,
                     Ready&& ready, Cycle&& cycle, const std::atomic<bool>& stop) {
    std::int64_t previous_wake = monotonic_ns();
    std::int64_t deadline = previous_wake + watchdog_ns;
    for (std::uint64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
      bool triggered = false;
      const std::int64_t hold_off = previous_wake + min_interval_ns;
      for (;;) {
        // The generation first, then the data: an event published after this look wakes
        // the wait below.
        const std::uint32_t seen = signal.generation();
        if (ready()) {
          // Too soon after the last release: wait out the hold-off (on the futex, so that
          // this stays the one system call; a notify meanwhile only brings newer data).
          if (monotonic_ns() >= hold_off || !signal.wait_until(seen, hold_off)) {
            triggered = true;
            break;
          }
          continue;
        }
        if (!signal.wait_until(seen, deadline)) {
          break;  // the watchdog
        }
      }
      const std::int64_t woke = monotonic_ns();
      const std::int64_t planned = triggered ? signal.last_stamp_ns() : deadline;
      wake_latency_.record_ns(woke - planned);
      const CycleInfo info{k, planned, woke, woke - previous_wake, triggered};
      previous_wake = woke;
      const bool keep_going = cycle(info);
      const std::int64_t done = monotonic_ns();
      record_cycle(k, woke, done);
      if (triggered) {
        triggered_.store(triggered_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        // watchdog_ns after the event, or later in phase if this cycle ran past that.
        deadline = next_release(planned + watchdog_ns - config_.period_ns, done);
      } else {
        deadline = next_release(deadline, done);
      }
      if (!keep_going) {
        break;
      }
    }
  }

  /// The release after `released` for a cycle that finished at `done_ns`, counting the
  /// release times it missed as overruns. Public for tests. Real-time safe.
  std::int64_t next_release(std::int64_t released, std::int64_t done_ns) noexcept;

  [[nodiscard]] const LatencyHistogram& wake_latency() const noexcept { return wake_latency_; }
  [[nodiscard]] const LatencyHistogram& exec_time() const noexcept { return exec_time_; }
  /// Release times missed because a cycle ran past them.
  [[nodiscard]] std::uint64_t overruns() const noexcept {
    return overruns_.load(std::memory_order_relaxed);
  }
  /// Cycles whose own execution took longer than a period (as opposed to overruns caused
  /// by a late wake-up, which the wake-latency histogram shows).
  [[nodiscard]] std::uint64_t exec_overruns() const noexcept {
    return exec_overruns_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t cycles() const noexcept {
    return cycles_.load(std::memory_order_relaxed);
  }
  /// run_triggered: the cycles an event released (the others were the watchdog's).
  [[nodiscard]] std::uint64_t triggered_cycles() const noexcept {
    return triggered_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] const PeriodicLoopConfig& config() const noexcept { return config_; }

 private:
  // What both loops record after a cycle: its execution time, an overrun of its own work,
  // and the count.
  void record_cycle(std::uint64_t index, std::int64_t woke_ns, std::int64_t done_ns) noexcept {
    exec_time_.record_ns(done_ns - woke_ns);
    if (done_ns - woke_ns > config_.period_ns) {
      exec_overruns_.store(exec_overruns_.load(std::memory_order_relaxed) + 1,
                           std::memory_order_relaxed);
    }
    cycles_.store(index + 1, std::memory_order_relaxed);
  }

  PeriodicLoopConfig config_;
  LatencyHistogram wake_latency_;
  LatencyHistogram exec_time_;
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> exec_overruns_{0};
  std::atomic<std::uint64_t> triggered_{0};
};

}  // namespace ddmr::rt
