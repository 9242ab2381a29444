#include "ddmr/calibration/geometry_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::calibration {
namespace {

/// One equation: the wheel angles turned and the time between its two yaw windows, what was
/// measured, and its weight.
struct Equation {
  EquationGroup group = EquationGroup::kStopYaw;
  double phi_left_rad = 0.0;
  double phi_right_rad = 0.0;
  double dt_s = 0.0;
  double measured = 0.0;  ///< yaw difference (rad) or leg length (m)
  double sigma = 0.0;
};

/// d sinc / dx (kinematics::sinc's slope).
double sinc_slope(double x) {
  return std::abs(x) < 1e-4 ? -x / 3.0 : (x * std::cos(x) - std::sin(x)) / (x * x);
}

double mean_sigma(const YawWindow& w, double floor_rad) {
  return std::max(floor_rad, std::sqrt(w.yaw_variance_rad2 / w.samples));
}

/// The model's value for `e` at `p`, and its gradient.
double model(const Equation& e, const Eigen::Vector4d& p, Eigen::Vector4d& grad) {
  const double rl = p[GeometryEstimate::kLeftRadius];
  const double rr = p[GeometryEstimate::kRightRadius];
  const double b = p[GeometryEstimate::kSeparation];
  const double turn = (rr * e.phi_right_rad - rl * e.phi_left_rad) / b;
  const Eigen::Vector4d dturn(-e.phi_left_rad / b, e.phi_right_rad / b, -turn / b, 0.0);
  if (e.group != EquationGroup::kLegLength) {
    grad = dturn;
    grad[GeometryEstimate::kYawDrift] = e.dt_s;
    return turn + p[GeometryEstimate::kYawDrift] * e.dt_s;
  }
  const double arc = 0.5 * (rl * e.phi_left_rad + rr * e.phi_right_rad);
  const Eigen::Vector4d darc(0.5 * e.phi_left_rad, 0.5 * e.phi_right_rad, 0.0, 0.0);
  const double sign = arc < 0.0 ? -1.0 : 1.0;
  const double s = kinematics::sinc(0.5 * turn);
  grad = sign * (darc * s + arc * sinc_slope(0.5 * turn) * 0.5 * dturn);
  return sign * arc * s;
}

std::vector<Equation> equations_of(const CalibrationRecord& record,
                                   const std::vector<double>& lengths, const FitOptions& o) {
  const auto& rests = record.rests;
  if (rests.size() != record.motions.size() + 1) {
    throw std::invalid_argument("calibration record: " + std::to_string(rests.size()) +
                                " stops for " + std::to_string(record.motions.size()) +
                                " legs (one stop before and after each leg)");
  }
  for (std::size_t i = 0; i < rests.size(); ++i) {
    const RestRecord& r = rests[i];
    if (r.first.samples < 2 || r.second.samples < 2) {
      throw std::invalid_argument("calibration record: stop " + std::to_string(i) +
                                  " has fewer than 2 IMU samples in a half");
    }
    if (r.count_spread > o.max_count_spread) {
      throw std::invalid_argument("calibration record: a wheel turned by " +
                                  std::to_string(r.count_spread) + " counts during stop " +
                                  std::to_string(i) + ": the robot was not at rest");
    }
  }
  const double rad_per_count = 2.0 * std::numbers::pi / record.encoder_counts_per_rev;
  std::vector<Equation> eqs;
  for (std::size_t i = 0; i < rests.size(); ++i) {
    const RestRecord& r = rests[i];
    Equation e;
    e.group = EquationGroup::kStopYaw;
    e.dt_s = r.second.t_mean_s - r.first.t_mean_s;
    e.measured = r.second.yaw_mean_rad - r.first.yaw_mean_rad;
    e.sigma = std::hypot(mean_sigma(r.first, o.yaw_sigma_floor_rad),
                         mean_sigma(r.second, o.yaw_sigma_floor_rad));
    eqs.push_back(e);
  }
  std::size_t straights = 0;
  std::size_t spins = 0;
  for (std::size_t i = 0; i < record.motions.size(); ++i) {
    const RestRecord& a = rests[i];
    const RestRecord& b = rests[i + 1];
    Equation e;
    e.group = EquationGroup::kLegYaw;
    e.phi_left_rad = static_cast<double>(b.left_counts - a.left_counts) * rad_per_count;
    e.phi_right_rad = static_cast<double>(b.right_counts - a.right_counts) * rad_per_count;
    e.dt_s = b.first.t_mean_s - a.second.t_mean_s;
    e.measured = b.first.yaw_mean_rad - a.second.yaw_mean_rad;
    e.sigma = std::hypot(mean_sigma(a.second, o.yaw_sigma_floor_rad),
                         mean_sigma(b.first, o.yaw_sigma_floor_rad));
    eqs.push_back(e);
    if (record.motions[i] == Segment::Kind::kStraight) {
      if (straights >= lengths.size()) {
        break;  // reported below with the counts
      }
      Equation l = e;
      l.group = EquationGroup::kLegLength;
      l.measured = lengths[straights];
      l.sigma = o.length_sigma_m;
      if (!(l.measured > 0.0) || !std::isfinite(l.measured)) {
        throw std::invalid_argument("calibration: leg length " + std::to_string(straights + 1) +
                                    " must be a finite number of metres > 0");
      }
      eqs.push_back(l);
      ++straights;
    } else {
      ++spins;
    }
  }
  std::size_t expected = 0;
  for (const auto kind : record.motions) {
    expected += kind == Segment::Kind::kStraight ? 1 : 0;
  }
  if (lengths.size() != expected) {
    throw std::invalid_argument("calibration: " + std::to_string(lengths.size()) +
                                " measured leg lengths for " + std::to_string(expected) +
                                " straight legs");
  }
  if (straights == 0 || spins == 0) {
    throw std::invalid_argument(
        "calibration: the run needs a straight leg (the scale) and a spin (the separation)");
  }
  if (!(o.length_sigma_m > 0.0)) {
    throw std::invalid_argument("calibration: the length sigma must be > 0");
  }
  return eqs;
}

}  // namespace

double GeometryEstimate::std_error(Parameter p) const {
  return std::sqrt(covariance(p, p));
}

std::pair<double, double> GeometryEstimate::radius_ratio() const {
  const double rl = value[kLeftRadius];
  const double rr = value[kRightRadius];
  const double ratio = rr / rl;
  const double relative_variance = covariance(kRightRadius, kRightRadius) / (rr * rr) +
                                   covariance(kLeftRadius, kLeftRadius) / (rl * rl) -
                                   2.0 * covariance(kLeftRadius, kRightRadius) / (rl * rr);
  return {ratio, ratio * std::sqrt(std::max(0.0, relative_variance))};
}

kinematics::DiffDriveGeometry GeometryEstimate::geometry() const {
  kinematics::DiffDriveGeometry g;
  g.wheel_radius_m = 0.5 * (value[kLeftRadius] + value[kRightRadius]);
  g.wheel_separation_m = value[kSeparation];
  g.wheel_radius_left_m = value[kLeftRadius];
  g.wheel_radius_right_m = value[kRightRadius];
  return g;
}

GeometryEstimate fit_geometry(const CalibrationRecord& record,
                              const std::vector<double>& leg_lengths_m, const FitOptions& o) {
  const std::vector<Equation> eqs = equations_of(record, leg_lengths_m, o);
  const auto n = static_cast<Eigen::Index>(eqs.size());
  GeometryEstimate est;
  est.equations = static_cast<int>(n);
  est.degrees_of_freedom = static_cast<int>(n) - 4;
  if (est.degrees_of_freedom < 1) {
    throw std::invalid_argument("calibration: too few equations for four unknowns");
  }
  Eigen::Vector4d p(o.initial.left_radius_m(), o.initial.right_radius_m(),
                    o.initial.wheel_separation_m, 0.0);
  // Parameter scales: the normal equations are solved, and convergence judged, in these.
  const Eigen::Vector4d scale(p[0], p[1], p[2], 1e-3);
  const auto group = [&](Eigen::Index i) {
    return static_cast<std::size_t>(eqs[static_cast<std::size_t>(i)].group);
  };
  std::array<double, 3>& noise = est.noise_scale;
  noise = {1.0, 1.0, 1.0};
  Eigen::MatrixXd jacobian(n, 4);  // weighted, in the scaled parameters
  Eigen::VectorXd residual(n);     // weighted
  const auto linearise = [&] {
    Eigen::Vector4d grad;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Equation& e = eqs[static_cast<std::size_t>(i)];
      const double sigma = e.sigma * noise[group(i)];
      residual[i] = (model(e, p, grad) - e.measured) / sigma;
      jacobian.row(i) = grad.cwiseProduct(scale).transpose() / sigma;
    }
  };
  // Gauss-Newton to the weighted least-squares minimum for the current weights.
  const auto solve = [&] {
    for (int it = 1; it <= o.max_iterations; ++it) {
      ++est.iterations;
      linearise();
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(jacobian);
      if (qr.rank() < 4) {
        throw std::invalid_argument(
            "calibration: the run does not determine both radii, the separation and the drift");
      }
      const Eigen::Vector4d step = qr.solve(-residual);
      p += scale.cwiseProduct(step);
      if (!p.allFinite() || p[0] <= 0.0 || p[1] <= 0.0 || p[2] <= 0.0) {
        throw std::runtime_error("calibration: the least squares left the physical range");
      }
      if (step.cwiseAbs().maxCoeff() < 1e-12) {
        linearise();
        return;
      }
    }
    throw std::runtime_error("calibration: the least squares did not converge in " +
                             std::to_string(o.max_iterations) + " iterations");
  };
  // Each group of equations (stops' yaw, legs' yaw, legs' lengths) is weighted by its stated
  // noise; when its residuals scatter more than that (wheel slip turns the robot between the
  // stops, beyond the IMU's noise), its noise is scaled up to what the residuals show, per
  // degree of freedom of the group (its redundancy: the sum of 1 - h_ii), and the fit
  // repeated. Never down: the IMU's scatter is measured and the tape's stated.
  Eigen::Matrix4d inverse_information;
  for (int round = 0;; ++round) {
    solve();
    inverse_information =
        (jacobian.transpose() * jacobian).ldlt().solve(Eigen::Matrix4d::Identity());
    std::array<double, 3> chi2{};
    std::array<double, 3> redundancy{};
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::RowVector4d j = jacobian.row(i);
      const double leverage = j * inverse_information * j.transpose();
      const double base = residual[i] * noise[group(i)];  // in units of the stated sigma
      chi2[group(i)] += base * base;
      redundancy[group(i)] += 1.0 - leverage;
    }
    std::array<double, 3> next{};
    for (std::size_t g = 0; g < 3; ++g) {
      next[g] = redundancy[g] >= 1.0 ? std::max(1.0, std::sqrt(chi2[g] / redundancy[g])) : 1.0;
    }
    bool settled = true;
    for (std::size_t g = 0; g < 3; ++g) {
      settled = settled && std::abs(next[g] / noise[g] - 1.0) < 1e-3;
    }
    noise = next;
    if (settled || round == 20) {
      solve();
      inverse_information =
          (jacobian.transpose() * jacobian).ldlt().solve(Eigen::Matrix4d::Identity());
      break;
    }
  }
  est.value = p;
  est.residual_scale = std::sqrt(residual.squaredNorm() / est.degrees_of_freedom);
  est.covariance = scale.asDiagonal() * inverse_information * scale.asDiagonal();
  return est;
}

}  // namespace ddmr::calibration
