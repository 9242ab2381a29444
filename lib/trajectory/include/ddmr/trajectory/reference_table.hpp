#pragma once

// The desired motion, tabulated at start-up on a uniform time grid, and looked up in the
// control loop in O(1) without allocation.

#include <vector>

namespace ddmr::trajectory {

/// One point of the desired motion. theta is kept continuous (unwrapped) in the table;
/// sample() wraps it to (-pi, pi].
struct ReferenceSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double v_m_s = 0.0;
  double omega_rad_s = 0.0;
  double kappa_1_m = 0.0;  ///< signed curvature
  double s_m = 0.0;        ///< arc length travelled along the curve
  double u = 0.0;          ///< curve parameter
};

class ReferenceTable {
 public:
  /// samples[k] must be at t = k * period_s. Throws std::invalid_argument when empty or
  /// the period is not positive.
  ReferenceTable(std::vector<ReferenceSample> samples, double period_s);

  /// Linear interpolation between grid points; before t = 0 the first sample, after the
  /// end the final pose at rest (v = omega = 0). Real-time safe.
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept;

  [[nodiscard]] double duration_s() const noexcept { return samples_.back().t_s; }
  [[nodiscard]] double period_s() const noexcept { return period_s_; }
  [[nodiscard]] double length_m() const noexcept { return samples_.back().s_m; }
  [[nodiscard]] const std::vector<ReferenceSample>& samples() const noexcept { return samples_; }

 private:
  std::vector<ReferenceSample> samples_;
  double period_s_;
};

}  // namespace ddmr::trajectory
