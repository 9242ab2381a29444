#include "ddmr/control/controller_registry.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ddmr/config/config_error.hpp"
#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/controller_factory.hpp"
#include "ddmr/control/parameter_table.hpp"
#include "ddmr/sim/simulation.hpp"
#include "ddmr/tune/parameter_space.hpp"

namespace ddmr::control {
namespace {

// A throw-away controller that exists only in this file: a proportional law on the
// robot-frame error, v = v_d + k_x e_x, omega = omega_d + k_y e_y + k_theta e_theta. Its
// config struct, descriptor and registration are all it takes to be loaded, tuned, built
// and simulated: nothing in lib/ names it.
struct ProportionalConfig {
  double kx_1_s = 2.0;
  double ky_1_ms = 8.0;
  double ktheta_1_s = 4.0;
};

class ProportionalController final : public Controller {
 public:
  explicit ProportionalController(const ProportionalConfig& c) noexcept : c_(c) {}
  void reset() noexcept override {}
  [[nodiscard]] ControllerOutput step(const ControllerInput& in) noexcept override {
    ControllerOutput out;
    out.error = kinematics::tracking_error(in.desired, in.estimate);
    out.command.v_m_s = in.desired_twist.v_m_s + c_.kx_1_s * out.error.x_m;
    out.command.omega_rad_s = in.desired_twist.omega_rad_s + c_.ky_1_ms * out.error.y_m +
                              c_.ktheta_1_s * out.error.theta_rad;
    return out;
  }
  [[nodiscard]] std::string_view name() const noexcept override { return "proportional"; }

 private:
  ProportionalConfig c_;
};

ControllerDescriptor proportional_descriptor() {
  static const ParameterTable<ProportionalConfig> table = [] {
    ParameterTable<ProportionalConfig> t;
    t.number("proportional.kx_1_s", [](ProportionalConfig& c) -> double& { return c.kx_1_s; },
             kNonNegative, {0.1, 50.0});
    t.number("proportional.ky_1_ms", [](ProportionalConfig& c) -> double& { return c.ky_1_ms; },
             kNonNegative, {0.1, 100.0});
    t.number(
        "proportional.ktheta_1_s", [](ProportionalConfig& c) -> double& { return c.ktheta_1_s; },
        kPositive);  // not tuned
    return t;
  }();
  return {"proportional",
          table.parameters(),
          [](const ControllerConfig& config) {
            return std::make_unique<ProportionalController>(table.build(config));
          },
          {}};  // no linearisation: the tuner checks no stability bound for it
}

/// The one registration line, run once before the tests that need it.
void register_proportional() {
  static const bool once = (register_controller(proportional_descriptor()), true);
  (void)once;
}

// A 1.1 m S-bend (tests/data/short-run.yaml's), started 2 cm to the left of the path.
std::string short_scenario(const std::string& controller_section) {
  return "robot:\n"
         "  wheel_radius_m: 0.0475\n"
         "  wheel_separation_m: 0.3\n"
         "trajectory:\n"
         "  points: [[0, 0], [0.3, 0], [0.5, 0.2], [0.7, 0.2], [1.0, 0.2]]\n"
         "profile:\n"
         "  kind: limited\n"
         "sim:\n"
         "  initial_offset:\n"
         "    y_m: 0.02\n"
         "control_rate_hz: 100\n"
         "controller:\n" +
         controller_section;
}

std::string error_of(const std::string& yaml) {
  try {
    (void)config::parse_scenario(yaml, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ControllerRegistry, ListsTheBuiltInControllersFirstInTheirOrder) {
  const std::vector<std::string>& kinds = controller_kinds();
  ASSERT_GE(kinds.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(kinds.begin(), kinds.begin() + 4),
            (std::vector<std::string>{"variable_pid", "fixed_pid", "kanayama", "feedforward"}));
  ASSERT_NE(find_controller("kanayama"), nullptr);
  EXPECT_EQ(find_controller("lqr"), nullptr);
  EXPECT_EQ(make_controller(ControllerConfig{})->name(), "variable_pid");
}

TEST(ControllerRegistry, BothPidsShareTheSignAndTheLimits) {
  // fixed_pid runs with variable_pid's limits and sign: one key, one value, one default.
  ControllerConfig c;
  EXPECT_EQ(c.choice("sign"), "stable");
  c.choose("sign", "paper_literal");
  EXPECT_DOUBLE_EQ(c.value("sign"), 1.0);
  EXPECT_DOUBLE_EQ(c.value("variable_pid.x_limits.output_limit"), 0.5);
  EXPECT_DOUBLE_EQ(c.value("fixed_pid.theta.ki"), 1550.0);
  EXPECT_THROW(c.choose("sign", "upside_down"), std::invalid_argument);
  EXPECT_THROW((void)c.value("variable_pid.x.a3"), std::invalid_argument);
  EXPECT_THROW(c.set("kanayama.kx", 1.0), std::invalid_argument);
}

TEST(ControllerRegistry, RefusesAControllerThatWouldBreakAnother) {
  EXPECT_THROW(register_controller({"kanayama", {}, nullptr, {}}), std::invalid_argument);
  ControllerParameter sign = *find_parameter("sign");
  sign.default_value = 1.0;  // the same key with another default
  EXPECT_THROW(register_controller({"bad_sign", {sign}, nullptr, {}}), std::invalid_argument);
  // A tuned key outside the controller's own section could not be written back.
  EXPECT_THROW(
      register_controller({"outside", {{"elsewhere.k", 1.0, {}, {0.1, 10.0}, {}}}, nullptr, {}}),
      std::invalid_argument);
  EXPECT_EQ(find_controller("bad_sign"), nullptr);
  EXPECT_EQ(find_controller("outside"), nullptr);
}

// The new controller goes through the normal loader (its keys, defaults and ranges, with
// the loader's messages), the tuner's parameter space and `ddmr sim`'s simulation.
TEST(ControllerRegistry, ARegisteredControllerIsLoadedTunedAndSimulated) {
  register_proportional();
  EXPECT_EQ(controller_kinds().back(), "proportional");

  const scenario::Scenario s = config::parse_scenario(
      short_scenario("  kind: proportional\n  proportional:\n    kx_1_s: 3\n"), "p.yaml");
  EXPECT_EQ(s.controller.kind, "proportional");
  EXPECT_DOUBLE_EQ(s.controller.value("proportional.kx_1_s"), 3.0);
  EXPECT_DOUBLE_EQ(s.controller.value("proportional.ky_1_ms"), 8.0);  // the struct's default

  EXPECT_EQ(error_of(short_scenario("  proportional:\n    ktheta_1_s: 0\n")),
            "test.yaml:14:17: controller.proportional.ktheta_1_s: value 0 is out of range (0, "
            "inf]");
  EXPECT_EQ(error_of(short_scenario("  proportional:\n    kq: 1\n")),
            "test.yaml:14:5: controller.proportional.kq: unknown key");

  const tune::ParameterSpace space("proportional", s.controller);
  ASSERT_EQ(space.size(), 2u);
  EXPECT_EQ(space.parameters()[0].name, "kx_1_s");
  EXPECT_DOUBLE_EQ(space.parameters()[0].start, 3.0);
  EXPECT_EQ(space.parameters()[1].name, "ky_1_ms");
  EXPECT_DOUBLE_EQ(space.parameters()[1].upper, 100.0);

  const runlog::RunSummary r = sim::run_simulation(s).summary;
  EXPECT_EQ(r.controller, "proportional");
  EXPECT_GT(r.e_max_m, 0.019);        // the initial offset
  EXPECT_LT(r.final_error_m, 0.005);  // pulled back onto the path
  EXPECT_GT(r.path_length_m, 0.9);
}

}  // namespace
}  // namespace ddmr::control
