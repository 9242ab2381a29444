#include "ddmr/telemetry/robot_partition.hpp"

#include <algorithm>

namespace ddmr::telemetry {

std::string robot_partition(std::string_view robot_id) {
  std::string p(kRobotPartitionPrefix);
  p += robot_id;
  return p;
}

bool partitions_grant(const std::vector<std::string>& partitions, std::string_view robot_id) {
  const std::string own = robot_partition(robot_id);
  return std::find(partitions.begin(), partitions.end(), own) != partitions.end();
}

}  // namespace ddmr::telemetry
