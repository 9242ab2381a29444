#include "ddmr/config/tuned_config_writer.hpp"

#include "ddmr/config/edited_config.hpp"

namespace ddmr::config {

std::string tuned_config_yaml(const std::string& source_path, const std::string& kind,
                              const std::vector<std::pair<std::string, double>>& values,
                              const std::string& plant_kind, double rate_hz,
                              const std::string& header) {
  std::vector<ConfigSetting> settings;
  settings.push_back({"controller.kind", kind});
  for (const auto& [key, value] : values) {
    settings.push_back({"controller." + kind + "." + key, value});
  }
  settings.push_back({"plant.kind", plant_kind});
  settings.push_back({"control_rate_hz", rate_hz});
  return edited_config_yaml(source_path, settings, header);
}

}  // namespace ddmr::config
