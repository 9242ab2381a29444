#include "ddmr/telemetry/sample_check.hpp"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "ddmr/scenario/robot_id.hpp"

namespace ddmr::telemetry {
namespace {

std::string id_problem(const std::string& id) {
  const std::string why = scenario::robot_id_problem(id);
  return why.empty() ? why : "robot_id: " + why;
}

std::string stamp_problem(std::uint64_t stamp_ns, std::uint64_t now_wall_ns) {
  if (stamp_ns > now_wall_ns && stamp_ns - now_wall_ns > kStampAheadMaxNs) {
    return "stamp_ns: more than 24 h ahead of this machine's clock";
  }
  return {};
}

std::string finite_problem(std::initializer_list<std::pair<const char*, double>> fields) {
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) {
      return std::string(name) + ": not a finite number";
    }
  }
  return {};
}

std::string enum_problem(const char* name, std::uint32_t value, std::uint32_t last) {
  if (value > last) {
    return std::string(name) + ": " + std::to_string(value) + " is outside the IDL enum (0.." +
           std::to_string(last) + ")";
  }
  return {};
}

// A text must be one C string of at most `max` bytes: a NUL inside it would be cut by every
// C-string path (and by Fast CDR when the text is serialised again).
std::string length_problem(const char* name, const std::string& s, std::size_t max) {
  if (s.size() > max) {
    return std::string(name) + ": " + std::to_string(s.size()) + " bytes, at most " +
           std::to_string(max);
  }
  if (s.find('\0') != std::string::npos) {
    return std::string(name) + ": a NUL byte at " + std::to_string(s.find('\0'));
  }
  return {};
}

// The six entries of RobotState's covariance as a PSD 3x3 (sample_check.hpp). A zero
// variance admits only zero covariances with it (within the slack of the largest entry).
std::string covariance_problem(const RobotState& s) {
  const double var[3] = {s.cov_xx_m2(), s.cov_yy_m2(), s.cov_theta_theta_rad2()};
  const char* var_name[3] = {"cov_xx_m2", "cov_yy_m2", "cov_theta_theta_rad2"};
  for (int i = 0; i < 3; ++i) {
    if (var[i] < 0.0) {
      return std::string(var_name[i]) + ": a negative variance";
    }
  }
  // (i, j) pairs: xy, x theta, y theta.
  const double cov[3] = {s.cov_xy_m2(), s.cov_x_theta_m_rad(), s.cov_y_theta_m_rad()};
  const int pair[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const double largest = std::fmax(std::fmax(var[0], var[1]), var[2]);
  double r[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    // The product of the roots: the root of the product overflows (1e300 each) or underflows.
    const double scale = std::sqrt(var[pair[k][0]]) * std::sqrt(var[pair[k][1]]);
    const bool degenerate = scale == 0.0;
    r[k] = degenerate ? 0.0 : cov[k] / scale;
    if ((degenerate && std::abs(cov[k]) > kCovarianceSlack * largest) ||
        std::abs(r[k]) > 1.0 + kCovarianceSlack) {
      return "covariance: not positive semi-definite (an entry beyond its two variances)";
    }
  }
  const double det = 1.0 + 2.0 * r[0] * r[1] * r[2] - r[0] * r[0] - r[1] * r[1] - r[2] * r[2];
  if (det < -kCovarianceSlack) {
    return "covariance: not positive semi-definite (a negative determinant)";
  }
  return {};
}

// The first problem of several, in order.
template <typename... Problems>
std::string first(Problems&&... problems) {
  std::string out;
  ((out.empty() ? (void)(out = std::forward<Problems>(problems)) : (void)0), ...);
  return out;
}

}  // namespace

std::string sample_problem(const RobotState& s, std::uint64_t now_wall_ns) {
  if (std::string why = id_problem(s.robot_id()); !why.empty()) {
    return why;
  }
  return first(
      stamp_problem(s.stamp_ns(), now_wall_ns),
      finite_problem({{"t_s", s.t_s()},
                      {"progress", s.progress()},
                      {"x_m", s.x_m()},
                      {"y_m", s.y_m()},
                      {"theta_rad", s.theta_rad()},
                      {"v_m_s", s.v_m_s()},
                      {"omega_rad_s", s.omega_rad_s()},
                      {"ref_x_m", s.ref_x_m()},
                      {"ref_y_m", s.ref_y_m()},
                      {"ref_theta_rad", s.ref_theta_rad()},
                      {"ref_v_m_s", s.ref_v_m_s()},
                      {"ref_omega_rad_s", s.ref_omega_rad_s()},
                      {"e_x_m", s.e_x_m()},
                      {"e_y_m", s.e_y_m()},
                      {"e_theta_rad", s.e_theta_rad()},
                      {"e_m", s.e_m()},
                      {"kp", s.kp()},
                      {"ki", s.ki()},
                      {"kd", s.kd()},
                      {"wheel_left_cmd_rad_s", s.wheel_left_cmd_rad_s()},
                      {"wheel_right_cmd_rad_s", s.wheel_right_cmd_rad_s()},
                      {"wheel_left_rad_s", s.wheel_left_rad_s()},
                      {"wheel_right_rad_s", s.wheel_right_rad_s()},
                      {"cov_xx_m2", s.cov_xx_m2()},
                      {"cov_xy_m2", s.cov_xy_m2()},
                      {"cov_yy_m2", s.cov_yy_m2()},
                      {"cov_x_theta_m_rad", s.cov_x_theta_m_rad()},
                      {"cov_y_theta_m_rad", s.cov_y_theta_m_rad()},
                      {"cov_theta_theta_rad2", s.cov_theta_theta_rad2()}}),
      enum_problem("link_health", static_cast<std::uint32_t>(s.link_health()), LINK_HEALTH_LOST),
      enum_problem("run_state", static_cast<std::uint32_t>(s.run_state()), RUN_STATE_STOPPED),
      covariance_problem(s));
}

std::string sample_problem(const LoopStats& s, std::uint64_t now_wall_ns) {
  if (std::string why = id_problem(s.robot_id()); !why.empty()) {
    return why;
  }
  return first(
      stamp_problem(s.stamp_ns(), now_wall_ns),
      finite_problem({{"wake_p50_us", s.wake_p50_us()},
                      {"wake_p99_us", s.wake_p99_us()},
                      {"wake_p999_us", s.wake_p999_us()},
                      {"wake_max_us", s.wake_max_us()},
                      {"exec_p50_us", s.exec_p50_us()},
                      {"exec_p99_us", s.exec_p99_us()},
                      {"exec_max_us", s.exec_max_us()}}),
      // link_error and link_event are fixed_string<159>: bounded by their type.
      enum_problem("link_state", static_cast<std::uint32_t>(s.link_state()), LINK_STATE_REFUSED));
}

std::string sample_problem(const Event& s, std::uint64_t now_wall_ns) {
  if (std::string why = id_problem(s.robot_id()); !why.empty()) {
    return why;
  }
  return first(
      stamp_problem(s.stamp_ns(), now_wall_ns),
      enum_problem("kind", static_cast<std::uint32_t>(s.kind()), EVENT_KIND_ESTIMATE_RECOVERED),
      length_problem("text", s.text(), kEventTextMaxBytes));
}

std::string sample_problem(const Command& s, std::uint64_t now_wall_ns) {
  if (std::string why = id_problem(s.robot_id()); !why.empty()) {
    return why;
  }
  return stamp_problem(s.stamp_ns(), now_wall_ns);
}

}  // namespace ddmr::telemetry
