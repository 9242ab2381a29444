#include "ddmr/runtime/command_latency.hpp"

#include <algorithm>

namespace ddmr::runtime {

void CommandLatency::on_written(const hal::WheelCommand& command,
                                std::int64_t written_ns) noexcept {
  if (command.sequence == 0) {
    return;
  }
  sent_[next_ % kKept] = {command.sequence, command.host_send_ns, written_ns};
  ++next_;
}

const CommandLatency::Sent* CommandLatency::find(std::uint32_t sequence) const noexcept {
  for (std::size_t i = 1; i <= std::min(next_, kKept); ++i) {
    const Sent& s = sent_[(next_ - i) % kKept];
    if (s.sequence == sequence) {
      return &s;
    }
  }
  return nullptr;
}

void CommandLatency::on_report(const hal::SensorFrame& frame) noexcept {
  const std::uint32_t taken = frame.last_command_sequence;
  const std::int64_t sample_ns = frame.board_sample_host_ns;
  if (taken != 0 && taken != last_taken_ && previous_sample_ns_ != 0) {
    // Taken after the previous report was sampled (it named an older command) and after it
    // was written; by this report's sampling. The middle of that, less its computation.
    if (const Sent* s = find(taken); s != nullptr) {
      const std::int64_t earliest = std::max(previous_sample_ns_, s->written_ns);
      if (sample_ns >= earliest) {
        histogram_.record_ns(earliest + (sample_ns - earliest) / 2 - s->computed_ns);
      }
    }
  }
  last_taken_ = taken;
  previous_sample_ns_ = sample_ns;
}

}  // namespace ddmr::runtime
