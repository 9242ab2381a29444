#include "ddmr/control/controller_registry.hpp"

#include <stdexcept>

#include "ddmr/control/feedforward_controller.hpp"
#include "ddmr/control/fixed_pid_controller.hpp"
#include "ddmr/control/kanayama_controller.hpp"
#include "ddmr/control/variable_pid_controller.hpp"

namespace ddmr::control {
namespace {

/// The built-in controllers, one line each. Their order is controller_kinds()'s.
std::vector<ControllerDescriptor> built_in() {
  return {
      variable_pid_descriptor(),
      fixed_pid_descriptor(),
      kanayama_descriptor(),
      feedforward_descriptor(),
  };
}

class Registry {
 public:
  Registry() {
    for (auto& d : built_in()) {
      add(std::move(d));
    }
  }

  void add(ControllerDescriptor d) {
    if (find(d.name) != nullptr) {
      throw std::invalid_argument("controller '" + d.name + "' is registered twice");
    }
    const std::string own = d.name + ".";
    for (const auto& p : d.parameters) {
      const ControllerParameter* other = parameter(p.key);
      if (other != nullptr && !(*other == p)) {
        throw std::invalid_argument("controller '" + d.name + "': controller." + p.key +
                                    " is declared differently by another controller");
      }
      if (p.tune.tunable() && p.key.compare(0, own.size(), own) != 0) {
        throw std::invalid_argument("controller '" + d.name + "': the tunable controller." + p.key +
                                    " is not below controller." + d.name);
      }
    }
    kinds_.push_back(d.name);
    list_.push_back(std::move(d));
  }

  [[nodiscard]] const ControllerDescriptor* find(std::string_view name) const {
    for (const auto& d : list_) {
      if (d.name == name) {
        return &d;
      }
    }
    return nullptr;
  }

  [[nodiscard]] const ControllerParameter* parameter(std::string_view key) const {
    for (const auto& d : list_) {
      for (const auto& p : d.parameters) {
        if (p.key == key) {
          return &p;
        }
      }
    }
    return nullptr;
  }

  [[nodiscard]] std::span<const ControllerDescriptor> list() const { return list_; }
  [[nodiscard]] const std::vector<std::string>& kinds() const { return kinds_; }

 private:
  std::vector<ControllerDescriptor> list_;
  std::vector<std::string> kinds_;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

std::span<const ControllerDescriptor> controllers() {
  return registry().list();
}

const ControllerDescriptor* find_controller(std::string_view name) {
  return registry().find(name);
}

const ControllerParameter* find_parameter(std::string_view key) {
  return registry().parameter(key);
}

const std::vector<std::string>& controller_kinds() {
  return registry().kinds();
}

void register_controller(ControllerDescriptor descriptor) {
  registry().add(std::move(descriptor));
}

}  // namespace ddmr::control
