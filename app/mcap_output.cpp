#include "mcap_output.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ddmr/scenario/scenario_builder.hpp"
#include "exit_codes.hpp"

namespace ddmr::app {
namespace {

/// The desired path for the recording's path channel: the reference every 0.1 s and its end.
void add_path(const scenario::Scenario& scenario, recording::RecorderConfig& rc) {
  std::vector<std::string> warnings;  // printed by the command itself
  const trajectory::NurbsCurve curve = scenario::build_curve(scenario.trajectory, warnings);
  const trajectory::ReferenceTable reference =
      scenario::build_reference(curve, scenario.profile, scenario.robot);
  rc.reference_duration_s = reference.duration_s();
  constexpr double kPathStep_s = 0.1;
  for (double t = 0.0;; t += kPathStep_s) {
    const trajectory::ReferenceSample r = reference.sample(std::min(t, reference.duration_s()));
    rc.path.push_back({r.x_m, r.y_m, r.theta_rad});
    if (t >= reference.duration_s()) {
      break;
    }
  }
}

}  // namespace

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
  add_path(scenario, rc);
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
