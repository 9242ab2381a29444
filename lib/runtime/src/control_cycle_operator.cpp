// The control cycle's operator hunk (operator_gate.hpp): commands from the SPSC queue, the
// deadman, the hold. Real-time safe.

#include <ctime>

#include "ddmr/runtime/control_cycle.hpp"

namespace ddmr::runtime {

void ControlCycle::take_operator_commands(const rt::CycleInfo& info) noexcept {
  const std::int64_t now = info.woke_ns;
  CommandOutcome o;
  auto report = [&] {
    o.t_s = t_s_.load(std::memory_order_relaxed);
    o.cycle = info.index;
    std::timespec wall{};
    clock_gettime(CLOCK_REALTIME, &wall);  // vDSO: no system call, no allocation
    o.applied_wall_ns = static_cast<std::uint64_t>(wall.tv_sec) * 1'000'000'000u +
                        static_cast<std::uint64_t>(wall.tv_nsec);
    if (config_.operator_outcomes != nullptr) {
      (void)config_.operator_outcomes->try_push(o);  // a full queue is counted in its drops
    }
  };
  if (config_.operator_commands != nullptr) {
    OperatorCommand c;
    // Bounded: at most the queue's capacity per period.
    for (std::size_t n = config_.operator_commands->capacity(); n > 0; --n) {
      if (!config_.operator_commands->try_pop(c)) {
        break;
      }
      if (gate_.apply(c, now, o)) {
        report();
      }
    }
  }
  if (gate_.check_deadman(now, o)) {
    report();
  }
  operator_mode_.store(gate_.mode(), std::memory_order_relaxed);
}

void ControlCycle::hold_for_operator(const rt::CycleInfo& info, hal::LinkHealth link) noexcept {
  send({}, info.woke_ns);
  paused_ns_ += info.since_last_ns;  // the reference waits for the robot
  operator_held_ = true;
  (void)telemetry_.try_push(resting_sample(
      info, link, gate_.mode() == OperatorMode::kEStopped ? RunState::kEStopped : RunState::kPaused,
      Fault::kNone));
}

}  // namespace ddmr::runtime
