#include "ddmr/tune/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ddmr::tune {
namespace {

double clamp_to(double v, double lo, double hi) {
  return std::clamp(v, lo, hi);
}

}  // namespace

ParameterSpace::ParameterSpace(const std::string& kind, const control::ControllerConfig& start)
    : kind_(kind), base_(start) {
  base_.kind = kind;
  auto add = [this](const std::string& name, double lo, double hi, double s) {
    params_.push_back({name, lo, hi, clamp_to(s, lo, hi)});
  };
  if (kind == "variable_pid") {
    const control::GainSchedule* channels[3] = {&start.variable_pid.x, &start.variable_pid.y,
                                                &start.variable_pid.theta};
    const char* names[3] = {"x", "y", "theta"};
    for (int c = 0; c < 3; ++c) {
      const auto& g = *channels[c];
      const std::string p = names[c];
      add(p + ".a1", 0.01, 200.0, g.a1);
      add(p + ".a2", 1e-3, 1e4, g.a2);
      add(p + ".b1", 1e-3, 5000.0, g.b1);
      add(p + ".b2", 1e-4, 1e4, g.b2);
      add(p + ".c1", 1e-4, 50.0, g.c1);
      add(p + ".c2", 1e-3, 1e3, g.c2);
    }
  } else if (kind == "fixed_pid") {
    const control::PidGains* channels[3] = {&start.fixed_x, &start.fixed_y, &start.fixed_theta};
    const char* names[3] = {"x", "y", "theta"};
    for (int c = 0; c < 3; ++c) {
      const std::string p = names[c];
      add(p + ".kp", 0.01, 200.0, channels[c]->kp);
      add(p + ".ki", 1e-3, 5000.0, channels[c]->ki);
      add(p + ".kd", 1e-4, 50.0, channels[c]->kd);
    }
  } else if (kind == "kanayama") {
    add("kx_1_s", 0.1, 100.0, start.kanayama.kx_1_s);
    add("ky_1_m2", 0.1, 1e4, start.kanayama.ky_1_m2);
    add("ktheta_1_m", 0.1, 500.0, start.kanayama.ktheta_1_m);
  } else {
    throw std::invalid_argument("controller '" + kind + "' has no coefficients to tune");
  }
}

std::vector<double> ParameterSpace::start_point() const {
  std::vector<double> x;
  for (const auto& p : params_)
    x.push_back(std::log10(p.start));
  return x;
}
std::vector<double> ParameterSpace::lower_bounds() const {
  std::vector<double> x;
  for (const auto& p : params_)
    x.push_back(std::log10(p.lower));
  return x;
}
std::vector<double> ParameterSpace::upper_bounds() const {
  std::vector<double> x;
  for (const auto& p : params_)
    x.push_back(std::log10(p.upper));
  return x;
}

std::vector<double> ParameterSpace::values(const std::vector<double>& x) const {
  std::vector<double> v;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    v.push_back(clamp_to(std::pow(10.0, x[i]), params_[i].lower, params_[i].upper));
  }
  return v;
}

control::ControllerConfig ParameterSpace::apply(const std::vector<double>& x) const {
  const std::vector<double> v = values(x);
  control::ControllerConfig c = base_;
  if (kind_ == "variable_pid") {
    control::GainSchedule* channels[3] = {&c.variable_pid.x, &c.variable_pid.y,
                                          &c.variable_pid.theta};
    for (int ch = 0; ch < 3; ++ch) {
      const std::size_t o = static_cast<std::size_t>(ch) * 6;
      *channels[ch] = {v[o], v[o + 1], v[o + 2], v[o + 3], v[o + 4], v[o + 5]};
    }
  } else if (kind_ == "fixed_pid") {
    control::PidGains* channels[3] = {&c.fixed_x, &c.fixed_y, &c.fixed_theta};
    for (int ch = 0; ch < 3; ++ch) {
      const std::size_t o = static_cast<std::size_t>(ch) * 3;
      *channels[ch] = {v[o], v[o + 1], v[o + 2]};
    }
  } else {
    c.kanayama = {v[0], v[1], v[2]};
  }
  return c;
}

}  // namespace ddmr::tune
