#pragma once

// The controller, the estimator and the tracking step a scenario describes, built once and
// shared by `ddmr sim` and `ddmr run` so that both run the same control code. Start-up only
// (allocates); the tracking step is then real-time safe.

#include <memory>

#include "ddmr/control/controller.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/scenario/scenario.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::scenario {

class ControlStack {
 public:
  /// `reference` must outlive the stack. Throws std::invalid_argument for an unknown
  /// controller.
  ControlStack(const Scenario& scenario, const trajectory::ReferenceTable& reference);
  ControlStack(const ControlStack&) = delete;
  ControlStack& operator=(const ControlStack&) = delete;

  [[nodiscard]] loop::TrackingStep& tracking() noexcept { return tracking_; }
  [[nodiscard]] const control::Controller& controller() const noexcept { return *controller_; }

 private:
  std::unique_ptr<control::Controller> controller_;
  estimation::OdometryEstimator estimator_;
  loop::TrackingStep tracking_;
};

}  // namespace ddmr::scenario
