#include "mcap_output.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "exit_codes.hpp"

namespace ddmr::app {

std::unique_ptr<recording::McapRecorder> open_mcap(const std::string& path,
                                                   const scenario::Scenario& scenario,
                                                   bool wall_clock) {
  if (path.empty()) {
    return nullptr;
  }
  recording::RecorderConfig rc;
  rc.robot_id = scenario.telemetry.robot_id;
  rc.period_ns = std::llround(1e9 / scenario.control_rate_hz);
  if (wall_clock) {
    rc.start_ns =
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count());
  }
  return std::make_unique<recording::McapRecorder>(path, rc);
}

bool close_mcap(recording::McapRecorder* recorder, const char* who) {
  if (recorder == nullptr) {
    return true;
  }
  try {
    recorder->close();
  } catch (const recording::RecordingError& e) {
    std::fprintf(stderr, "%s: %s\n", who, escaped_text(e.what()).c_str());
    return false;
  }
  return true;
}

}  // namespace ddmr::app
