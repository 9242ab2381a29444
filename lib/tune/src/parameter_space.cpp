#include "ddmr/tune/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ddmr/control/controller_registry.hpp"

namespace ddmr::tune {
namespace {

double clamp_to(double v, double lo, double hi) {
  return std::clamp(v, lo, hi);
}

}  // namespace

ParameterSpace::ParameterSpace(const std::string& kind, const control::ControllerConfig& start)
    : base_(start) {
  base_.kind = kind;
  if (const control::ControllerDescriptor* d = control::find_controller(kind)) {
    // The registry holds tunable keys below controller.<kind>: strip that for the name.
    const std::size_t own = kind.size() + 1;
    for (const auto& p : d->parameters) {
      if (p.tune.tunable()) {
        params_.push_back({p.key.substr(own), p.key, p.tune.lower, p.tune.upper,
                           clamp_to(start.value(p.key), p.tune.lower, p.tune.upper)});
      }
    }
  }
  if (params_.empty()) {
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
  for (std::size_t i = 0; i < params_.size(); ++i) {
    c.set(params_[i].key, v[i]);
  }
  return c;
}

}  // namespace ddmr::tune
