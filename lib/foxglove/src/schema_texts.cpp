#include "ddmr/foxglove/schema_texts.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace ddmr::foxglove {
namespace {

// The ROS 2 .msg definitions (ros2/common_interfaces, geometry2; comments left out), by
// "pkg/Type" as a ros2msg schema's MSG: lines name them.
const std::map<std::string_view, std::string_view>& definitions() {
  static const std::map<std::string_view, std::string_view> defs{
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n"},
      {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"nav_msgs/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"sensor_msgs/JointState",
       "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
       "float64[] effort\n"},
      {"diagnostic_msgs/KeyValue", "string key\nstring value\n"},
      {"diagnostic_msgs/DiagnosticStatus",
       "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\n"
       "string message\nstring hardware_id\nKeyValue[] values\n"},
      {"diagnostic_msgs/DiagnosticArray", "std_msgs/Header header\nDiagnosticStatus[] status\n"},
  };
  return defs;
}

struct SchemaRow {
  std::string_view name;               // "nav_msgs/msg/Odometry"
  std::string_view root;               // its definition's key
  std::vector<std::string_view> uses;  // every type it uses, each once
};

const std::vector<SchemaRow>& rows() {
  static const std::vector<SchemaRow> r{
      {"nav_msgs/msg/Odometry",
       "nav_msgs/Odometry",
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
        "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
        "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist", "geometry_msgs/Vector3"}},
      {"geometry_msgs/msg/PoseStamped",
       "geometry_msgs/PoseStamped",
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point",
        "geometry_msgs/Quaternion"}},
      {"nav_msgs/msg/Path",
       "nav_msgs/Path",
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseStamped",
        "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"}},
      {"tf2_msgs/msg/TFMessage",
       "tf2_msgs/TFMessage",
       {"geometry_msgs/TransformStamped", "std_msgs/Header", "builtin_interfaces/Time",
        "geometry_msgs/Transform", "geometry_msgs/Vector3", "geometry_msgs/Quaternion"}},
      {"sensor_msgs/msg/JointState",
       "sensor_msgs/JointState",
       {"std_msgs/Header", "builtin_interfaces/Time"}},
      {"diagnostic_msgs/msg/DiagnosticArray",
       "diagnostic_msgs/DiagnosticArray",
       {"std_msgs/Header", "builtin_interfaces/Time", "diagnostic_msgs/DiagnosticStatus",
        "diagnostic_msgs/KeyValue"}},
  };
  return r;
}

std::string compose(const SchemaRow& row) {
  const auto& defs = definitions();
  std::string text(defs.at(row.root));
  for (std::string_view use : row.uses) {
    text += std::string(80, '=');
    text += "\nMSG: ";
    text += use;
    text += '\n';
    text += defs.at(use);
  }
  return text;
}

}  // namespace

std::string_view ros2msg_schema(std::string_view schema_name) {
  static const std::map<std::string_view, std::string> schemas = [] {
    std::map<std::string_view, std::string> m;
    for (const SchemaRow& row : rows())
      m.emplace(row.name, compose(row));
    return m;
  }();
  const auto it = schemas.find(schema_name);
  if (it == schemas.end())
    throw std::invalid_argument("no ros2msg schema for \"" + std::string(schema_name) + "\"");
  return it->second;
}

}  // namespace ddmr::foxglove
