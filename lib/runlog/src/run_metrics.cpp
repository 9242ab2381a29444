#include "ddmr/runlog/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "ddmr/estimation/position_ellipse.hpp"
#include "ddmr/kinematics/angle.hpp"
#include "ddmr/trajectory/closest_point.hpp"

namespace ddmr::runlog {

RunMetrics::RunMetrics(const trajectory::NurbsCurve& curve, double reference_duration_s,
                       double reference_length_m, bool contour_error) noexcept
    : curve_(curve), contour_(contour_error) {
  s_.duration_s = reference_duration_s;
  s_.reference_length_m = reference_length_m;
}

void RunMetrics::add(const StepRecord& r, bool saturated) noexcept {
  ++s_.steps;
  if (saturated) {
    ++s_.saturated_steps;
  }
  if (have_last_) {
    s_.path_length_m += std::hypot(r.truth.x_m - last_truth_.x_m, r.truth.y_m - last_truth_.y_m);
    const double dt = r.t_s - last_t_;
    if (dt > 0.0 && r.t_s <= s_.duration_s + 1e-9) {
      const double dl = (r.wheel_command.left_rad_s - last_command_.left_rad_s) / dt;
      const double dr = (r.wheel_command.right_rad_s - last_command_.right_rad_s) / dt;
      sum_rate2_ += 0.5 * (dl * dl + dr * dr);
    }
  }
  last_truth_ = r.truth;
  last_covariance_ = r.estimate_covariance;
  last_command_ = r.wheel_command;
  last_t_ = r.t_s;
  have_last_ = true;
  s_.final_error_m = r.position_error_m;
  if (r.estimate_health.level > s_.estimate_health.level) {
    s_.estimate_health = r.estimate_health;
    s_.estimate_health.since_s = r.t_s;  // on the trajectory's clock, not the readings'
  }
  s_.wheel_speed_max_rad_s =
      std::max({s_.wheel_speed_max_rad_s, std::abs(r.wheel_measured.left_rad_s),
                std::abs(r.wheel_measured.right_rad_s)});
  if (r.t_s > s_.duration_s + 1e-9) {
    return;  // errors count over the motion only
  }
  ++in_motion_;
  s_.e_max_m = std::max(s_.e_max_m, r.position_error_m);
  sum_e2_ += r.position_error_m * r.position_error_m;
  s_.heading_err_max_rad = std::max(s_.heading_err_max_rad, std::abs(r.heading_error_rad));
  const double estimate_e =
      std::hypot(r.reference.x_m - r.estimate.x_m, r.reference.y_m - r.estimate.y_m);
  const double estimate_heading =
      std::abs(kinematics::wrap_angle(r.reference.theta_rad - r.estimate.theta_rad));
  s_.e_max_estimate_m = std::max(s_.e_max_estimate_m, estimate_e);
  sum_estimate_e2_ += estimate_e * estimate_e;
  s_.heading_err_max_estimate_rad = std::max(s_.heading_err_max_estimate_rad, estimate_heading);
  if (r.t_s >= RunSummary::kSettledFrom_s) {
    s_.e_max_settled_m = std::max(s_.e_max_settled_m, r.position_error_m);
    s_.heading_err_max_settled_rad =
        std::max(s_.heading_err_max_settled_rad, std::abs(r.heading_error_rad));
    s_.e_max_estimate_settled_m = std::max(s_.e_max_estimate_settled_m, estimate_e);
    s_.heading_err_max_estimate_settled_rad =
        std::max(s_.heading_err_max_estimate_settled_rad, estimate_heading);
  }
  if (!contour_) {
    return;
  }
  // Contour error: distance to the curve near the reference's own parameter.
  const double window = 0.05 * (curve_.u_max() - curve_.u_min());
  const auto proj =
      trajectory::closest_point(curve_, {r.truth.x_m, r.truth.y_m}, r.reference.u - window,
                                r.reference.u + window, 24, r.reference.u);
  s_.contour_err_max_m = std::max(s_.contour_err_max_m, proj.distance_m);
}

RunSummary RunMetrics::summary() const {
  RunSummary out = s_;
  out.e_rms_m = in_motion_ > 0 ? std::sqrt(sum_e2_ / static_cast<double>(in_motion_)) : 0.0;
  out.e_rms_estimate_m =
      in_motion_ > 0 ? std::sqrt(sum_estimate_e2_ / static_cast<double>(in_motion_)) : 0.0;
  const estimation::PositionEllipse ellipse = estimation::position_ellipse(last_covariance_, 3.0);
  out.final_position_3sigma_major_m = ellipse.major_m;
  out.final_position_3sigma_minor_m = ellipse.minor_m;
  out.final_heading_3sigma_rad = 3.0 * std::sqrt(std::max(0.0, last_covariance_.theta_theta_rad2));
  out.command_rate_rms_rad_s2 =
      in_motion_ > 1 ? std::sqrt(sum_rate2_ / static_cast<double>(in_motion_ - 1)) : 0.0;
  return out;
}

void print_summary(std::ostream& out, const RunSummary& s) {
  if (!s.measured_against.empty()) {
    out << "errors measured from   " << s.measured_against << '\n';
  }
  char buf[1536];
  std::snprintf(buf, sizeof buf,
                "controller            %s\n"
                "plant                 %s at %.0f Hz\n"
                "max position error    %.4f mm\n"
                "rms position error    %.4f mm\n"
                "max heading error     %.4f deg\n"
                "max contour error     %.4f mm\n"
                "max error after %.0f s   %.4f mm, %.4f deg\n"
                "final position error  %.4f mm\n"
                "peak wheel speed      %.3f rad/s\n"
                "path length           %.3f m travelled, %.3f m desired\n"
                "duration              %.2f s (%ld steps, %ld wheel-saturated)\n"
                "final 3-sigma         position %.3f mm x %.3f mm, heading %.4f deg "
                "(the estimate's own)\n",
                s.controller.c_str(), s.plant.c_str(), s.rate_hz, s.e_max_m * 1e3, s.e_rms_m * 1e3,
                s.heading_err_max_rad * 180.0 / std::numbers::pi, s.contour_err_max_m * 1e3,
                RunSummary::kSettledFrom_s, s.e_max_settled_m * 1e3,
                s.heading_err_max_settled_rad * 180.0 / std::numbers::pi, s.final_error_m * 1e3,
                s.wheel_speed_max_rad_s, s.path_length_m, s.reference_length_m, s.duration_s,
                s.steps, s.saturated_steps, s.final_position_3sigma_major_m * 1e3,
                s.final_position_3sigma_minor_m * 1e3,
                s.final_heading_3sigma_rad * 180.0 / std::numbers::pi);
  out << buf;
  // Saturated periods are periods in which the wheels, not the controller's law, decided the
  // motion: the printed errors are then not the controller's to claim, and a reader of the
  // summary should see that before the numbers are quoted.
  if (s.steps > 0 && s.saturated_steps * 10 > s.steps) {
    std::snprintf(buf, sizeof buf,
                  "warning               the wheels were at their speed limit in %.0f %% of the "
                  "periods: the controller asked for more than the motors give, so the motion was "
                  "the limit's, not the control law's (docs/tuning.md; config/tuned/ has gains "
                  "tuned for this robot)\n",
                  100.0 * static_cast<double>(s.saturated_steps) / static_cast<double>(s.steps));
    out << buf;
  }
  print_estimate_health(out, s.estimate_health);
}

void print_estimate_health(std::ostream& out, const estimation::EstimateHealth& h) {
  if (h.level == estimation::EstimateLevel::kOk) {
    return;  // the complementary estimator's always, and a filter's whose sensors agreed
  }
  char buf[512];
  std::snprintf(buf, sizeof buf, "estimate              %s at t = %.2f s: %s",
                estimation::level_name(h.level), h.since_s, estimation::reason_text(h.reason));
  out << buf;
  if (h.reason == estimation::EstimateReason::kHeadingJumped) {
    std::snprintf(buf, sizeof buf, " (%.3f rad)", h.heading_jump_rad);
    out << buf;
  } else if (h.reason == estimation::EstimateReason::kWheelsDisagreeWithGyro) {
    std::snprintf(buf, sizeof buf, " (the wheels %.1f times noisier than configured)",
                  h.slip_ratio);
    out << buf;
  }
  out << '\n';
}

void write_summary_json(std::ostream& out, const RunSummary& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\n  \"controller\": \"%s\",\n  \"plant\": \"%s\",\n  \"rate_hz\": %.17g,\n"
                "  \"e_max_m\": %.17g,\n  \"e_rms_m\": %.17g,\n  \"heading_err_max_rad\": %.17g,\n"
                "  \"contour_err_max_m\": %.17g,\n  \"wheel_speed_max_rad_s\": %.17g,\n"
                "  \"path_length_m\": %.17g,\n  \"reference_length_m\": %.17g,\n"
                "  \"duration_s\": %.17g,\n  \"final_error_m\": %.17g,\n"
                "  \"e_max_settled_m\": %.17g,\n  \"heading_err_max_settled_rad\": %.17g,\n"
                "  \"final_position_3sigma_major_m\": %.17g,\n"
                "  \"final_position_3sigma_minor_m\": %.17g,\n"
                "  \"final_heading_3sigma_rad\": %.17g,\n"
                "  \"estimate_level\": \"%s\",\n  \"estimate_since_s\": %.17g,\n"
                "  \"steps\": %ld,\n  \"saturated_steps\": %ld\n}\n",
                s.controller.c_str(), s.plant.c_str(), s.rate_hz, s.e_max_m, s.e_rms_m,
                s.heading_err_max_rad, s.contour_err_max_m, s.wheel_speed_max_rad_s,
                s.path_length_m, s.reference_length_m, s.duration_s, s.final_error_m,
                s.e_max_settled_m, s.heading_err_max_settled_rad, s.final_position_3sigma_major_m,
                s.final_position_3sigma_minor_m, s.final_heading_3sigma_rad,
                estimation::level_name(s.estimate_health.level), s.estimate_health.since_s, s.steps,
                s.saturated_steps);
  out << buf;
}

void write_summary_json(std::ostream& out, const RunSummary& s,
                        const std::vector<SummaryCounter>& counters) {
  std::ostringstream base;
  write_summary_json(base, s);
  std::string text = base.str();
  text.resize(text.rfind('}'));  // reopened: "...\n" before the closing brace
  text.pop_back();
  for (const SummaryCounter& c : counters) {
    text += ",\n  \"" + std::string(c.key) + "\": " + std::to_string(c.value);
  }
  out << text << "\n}\n";
}

}  // namespace ddmr::runlog
