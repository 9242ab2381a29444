// ddmr-topics-table: prints the DDS topics table (lib/telemetry topics.hpp) as the
// Markdown of docs/telemetry.md, between its <!-- topics:begin --> and <!-- topics:end -->
// markers. telemetry.topics_doc compares the two; to update the docs, paste this output.

#include <cstdio>
#include <string>

#include "ddmr/telemetry/topics.hpp"

namespace {

using namespace ddmr::telemetry;

std::string hz(double rate_hz) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g Hz", rate_hz);
  return buf;
}

std::string rate_cell(const TopicSpec& t) {
  std::string cell = t.nominal_rate_hz > 0.0 ? hz(t.nominal_rate_hz) : "on change";
  if (t.rate_note[0] != '\0') {
    cell += std::string(" (") + t.rate_note + ")";
  }
  return cell;
}

std::string qos_cell(const TopicSpec& t) {
  const TopicQos& q = t.qos;
  std::string cell = q.reliability == Reliability::kReliable ? "reliable" : "best effort";
  cell += q.durability == Durability::kTransientLocal ? ", **transient local**" : ", volatile";
  cell += ", keep last " + std::to_string(q.writer_depth);
  if (t.family == TopicFamily::kDdmr && q.reader_depth != q.writer_depth) {
    cell += " (monitor " + std::to_string(q.reader_depth) + ")";
  }
  if (q.deadline_ms > 0) {
    cell += ", deadline " + std::to_string(q.deadline_ms) + " ms";
  }
  return cell;
}

}  // namespace

int main() {
  std::printf("| topic | type | rate | QoS |\n|---|---|---|---|\n");
  for (const TopicSpec& t : kTopics) {
    std::string name = std::string("`") + t.name + "`";
    if (t.family == TopicFamily::kRos2) {
      name += " (ROS 2 `" + std::string(ros2_name(t)) + "`, with `telemetry.ros2_compat`)";
    }
    std::printf("| %s | `%s` | %s | %s |\n", name.c_str(), t.type_name, rate_cell(t).c_str(),
                qos_cell(t).c_str());
  }
  return 0;
}
