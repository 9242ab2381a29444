#pragma once

// A controller's parameters bound to the fields of its own config struct: one table gives
// both the descriptor's parameters (data, for the loader and the tuner) and the typed config
// the controller is built from, so each YAML key is written once, beside the field it sets.
// Start-up only (allocates); the controller then runs on its typed config alone.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ddmr/control/controller_config.hpp"
#include "ddmr/control/controller_parameter.hpp"

namespace ddmr::control {

template <class Config>
class ParameterTable {
 public:
  /// A number at `key` stored in field(config); the default is the field's value in Config{}.
  /// `field` is callable as double&(Config&).
  template <class Field>
  ParameterTable& number(std::string key, Field field, ParameterRange range, TuneRange tune = {}) {
    Config defaults{};
    params_.push_back({std::move(key), field(defaults), range, tune, {}});
    setters_.push_back([field](Config& c, double v) { field(c) = v; });
    return *this;
  }

  /// A named choice at `key` stored in field(config) (callable as Enum&(Config&)); the
  /// default is the field's value in Config{}, which must be one of `options`.
  template <class Enum, class Field>
  ParameterTable& choice(std::string key, Field field,
                         std::vector<std::pair<std::string, Enum>> options) {
    Config defaults{};
    ControllerParameter p{std::move(key), -1.0, {}, {}, {}};
    for (std::size_t i = 0; i < options.size(); ++i) {
      p.choices.push_back(options[i].first);
      if (options[i].second == field(defaults)) {
        p.default_value = static_cast<double>(i);
      }
    }
    if (p.default_value < 0.0) {
      throw std::logic_error(p.key + ": the default is not one of the choices");
    }
    params_.push_back(std::move(p));
    setters_.push_back([field, options](Config& c, double v) {
      field(c) = options.at(static_cast<std::size_t>(v)).second;
    });
    return *this;
  }

  [[nodiscard]] const std::vector<ControllerParameter>& parameters() const noexcept {
    return params_;
  }

  /// Config{} with every parameter of the table set from `values`.
  [[nodiscard]] Config build(const ControllerConfig& values) const {
    Config c{};
    for (std::size_t i = 0; i < params_.size(); ++i) {
      setters_[i](c, values.value(params_[i].key));
    }
    return c;
  }

 private:
  std::vector<ControllerParameter> params_;
  std::vector<std::function<void(Config&, double)>> setters_;
};

}  // namespace ddmr::control
