#include "ddmr/config/edited_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/config/tuned_config_writer.hpp"

namespace ddmr::config {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

const std::string kSource =
    "robot:\n"
    "  wheel_radius_m: 0.0475\n"
    "  wheel_separation_m: 0.3\n"
    "trajectory:\n"
    "  points: [[0, 0], [1, 0], [1, 1], [2, 1]]\n"
    "plant:\n"
    "  kind: realistic\n"
    "  wheel_radius_scale_left: 1.03\n";

TEST(EditedConfig, SetsNestedKeysKeepsTheRestAndLeadsWithTheHeader) {
  const std::string source = write_temp("ddmr_edited_config_source.yaml", kSource);
  const std::string text = edited_config_yaml(source,
                                              {{"robot.calibrated.wheel_radius_left_m", 0.0489251},
                                               {"robot.calibrated.wheel_separation_m", 0.2987},
                                               {"controller.kind", std::string("kanayama")}},
                                              "Written by: a test\nsecond line");
  EXPECT_EQ(text.rfind("# Written by: a test\n# second line\n", 0), 0u) << text;
  const scenario::Scenario s =
      parse_scenario(text, write_temp("ddmr_edited_config_out.yaml", text));
  ASSERT_TRUE(s.robot.calibrated.has_value());
  EXPECT_DOUBLE_EQ(s.robot.calibrated->left_radius_m(), 0.0489251);
  EXPECT_DOUBLE_EQ(s.robot.calibrated->right_radius_m(), 0.0475);
  EXPECT_DOUBLE_EQ(s.robot.calibrated->wheel_separation_m, 0.2987);
  EXPECT_EQ(s.controller.kind, "kanayama");
  // What was not set is as it was: the same physical (simulated) robot.
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_radius_m, 0.0475);
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_separation_m, 0.3);
  EXPECT_DOUBLE_EQ(s.realistic.wheel_radius_scale_left, 1.03);
  EXPECT_EQ(s.plant, scenario::PlantKind::kRealistic);
}

TEST(EditedConfig, TunedConfigSetsTheControllerPlantAndRate) {
  const std::string source = write_temp("ddmr_edited_config_tuned.yaml", kSource);
  const std::string text =
      tuned_config_yaml(source, "kanayama", {{"kx_1_s", 3.5}}, "ideal", 250.0, "h");
  const scenario::Scenario s =
      parse_scenario(text, write_temp("ddmr_edited_config_tuned_out.yaml", text));
  EXPECT_EQ(s.controller.kind, "kanayama");
  EXPECT_DOUBLE_EQ(s.controller.value("kanayama.kx_1_s"), 3.5);
  EXPECT_EQ(s.plant, scenario::PlantKind::kIdeal);
  EXPECT_DOUBLE_EQ(s.control_rate_hz, 250.0);
  EXPECT_FALSE(s.robot.calibrated.has_value());
}

TEST(EditedConfig, AnUnreadableSourceIsAConfigError) {
  EXPECT_THROW((void)edited_config_yaml("/nonexistent/ddmr.yaml", {}, ""), ConfigError);
}

}  // namespace
}  // namespace ddmr::config
