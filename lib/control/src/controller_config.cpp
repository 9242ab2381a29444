#include "ddmr/control/controller_config.hpp"

#include <stdexcept>

#include "ddmr/control/controller_registry.hpp"

namespace ddmr::control {
namespace {

const ControllerParameter& declared(std::string_view key) {
  const ControllerParameter* p = find_parameter(key);
  if (p == nullptr) {
    throw std::invalid_argument("no controller has the parameter controller." + std::string(key));
  }
  return *p;
}

const ControllerParameter& declared_choice(std::string_view key) {
  const ControllerParameter& p = declared(key);
  if (p.choices.empty()) {
    throw std::invalid_argument("controller." + p.key + " is a number, not a choice");
  }
  return p;
}

}  // namespace

double ControllerConfig::value(std::string_view key) const {
  const auto it = values_.find(key);
  return it != values_.end() ? it->second : declared(key).default_value;
}

void ControllerConfig::set(std::string_view key, double value) {
  (void)declared(key);
  values_.insert_or_assign(std::string(key), value);
}

const std::string& ControllerConfig::choice(std::string_view key) const {
  const ControllerParameter& p = declared_choice(key);
  return p.choices.at(static_cast<std::size_t>(value(key)));
}

void ControllerConfig::choose(std::string_view key, std::string_view name) {
  const ControllerParameter& p = declared_choice(key);
  for (std::size_t i = 0; i < p.choices.size(); ++i) {
    if (p.choices[i] == name) {
      set(key, static_cast<double>(i));
      return;
    }
  }
  throw std::invalid_argument("controller." + p.key + ": '" + std::string(name) +
                              "' is not one of its choices");
}

}  // namespace ddmr::control
