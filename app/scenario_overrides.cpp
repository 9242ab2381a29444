#include "scenario_overrides.hpp"

#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/controller_factory.hpp"

namespace ddmr::app {

void ScenarioOverrides::add_to(CLI::App& cmd, bool control_options) {
  cmd.add_option("--config", config_path, "Scenario YAML file (docs/config.md)")->required();
  if (!control_options) {
    return;
  }
  cmd.add_option("--controller", controller, "Override controller.kind")
      ->check(CLI::IsMember(control::controller_kinds()));
  cmd.add_option("--plant", plant, "Override plant.kind")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  cmd.add_option("--profile", profile, "Override profile.kind")
      ->check(CLI::IsMember({"paper", "limited"}));
  cmd.add_option("--rate-hz", rate_hz, "Override the control rate")
      ->check(CLI::Range(1.0, 100000.0));
  cmd.add_option("--seed", seed, "Override plant.seed")->check(CLI::NonNegativeNumber);
}

scenario::Scenario ScenarioOverrides::load() const {
  scenario::Scenario s = config::load_scenario(config_path);
  if (!controller.empty()) {
    s.controller.kind = controller;
  }
  if (plant == "ideal") {
    s.plant = scenario::PlantKind::kIdeal;
  } else if (plant == "realistic") {
    s.plant = scenario::PlantKind::kRealistic;
  }
  if (profile == "paper") {
    s.profile.kind = scenario::ProfileConfig::Kind::kPaper;
  } else if (profile == "limited") {
    s.profile.kind = scenario::ProfileConfig::Kind::kLimited;
  }
  if (rate_hz > 0.0) {
    s.control_rate_hz = rate_hz;
  }
  if (seed >= 0) {
    s.realistic.seed = static_cast<std::uint64_t>(seed);
  }
  return s;
}

}  // namespace ddmr::app
