#include "ddmr/config/edited_config.hpp"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "ddmr/config/config_error.hpp"

namespace ddmr::config {
namespace {

/// node[a][b]...[z] = value for the dotted path "a.b...z" (any depth: each descriptor's
/// parameters decide theirs).
void set_at(YAML::Node node, const std::string& path, const ConfigSetting& setting) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) {
    std::visit([&](const auto& v) { node[path] = v; }, setting.value);
  } else {
    set_at(node[path.substr(0, dot)], path.substr(dot + 1), setting);
  }
}

}  // namespace

std::string edited_config_yaml(const std::string& source_path,
                               const std::vector<ConfigSetting>& settings,
                               const std::string& header) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(source_path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_path + ": " + e.msg);
  }
  for (const ConfigSetting& s : settings) {
    set_at(root, s.path, s);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << root;
  std::ostringstream text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) {
    text << "# " << line << '\n';
  }
  text << out.c_str() << '\n';
  return text.str();
}

}  // namespace ddmr::config
