#include "ddmr/telemetry/receive_boundary.hpp"

#include <time.h>

#include <sstream>

#include "ddmr/telemetry/guarded_type.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::telemetry {

std::uint64_t receiver_wall_clock_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

std::uint64_t ReceiveBoundary::rejected() const noexcept {
  return rejected_.load(std::memory_order_relaxed) + undecodable_samples();
}

std::string ReceiveBoundary::last_report() const {
  std::lock_guard lock(mutex_);
  return last_report_;
}

bool ReceiveBoundary::check(eprosima::fastdds::dds::DataReader* reader, const std::string& why,
                            const eprosima::fastdds::dds::SampleInfo& info) noexcept {
  if (why.empty()) {
    return true;
  }
  rejected_.fetch_add(1, std::memory_order_relaxed);
  try {
    const auto& prefix = info.sample_identity.writer_guid().guidPrefix;
    {
      std::lock_guard lock(mutex_);
      if (reported_.size() >= kReportedSendersMax || !reported_.insert(prefix).second) {
        return false;
      }
    }
    std::ostringstream guid;
    guid << prefix;
    const std::string who = peers_ != nullptr ? peers_->of(prefix) : "a participant";
    const std::string line = "rejected a " + reader->get_topicdescription()->get_name() +
                             " sample from " + who + " (participant " + guid.str() +
                             "): " + text::escaped(why) +
                             "; further rejections from it are only counted";
    {
      std::lock_guard lock(mutex_);
      last_report_ = line;
    }
    if (report_) {
      report_(line);
    }
  } catch (...) {
    // Out of memory while reporting: the rejection is counted, the report lost.
  }
  return false;
}

}  // namespace ddmr::telemetry
