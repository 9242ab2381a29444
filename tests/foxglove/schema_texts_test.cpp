#include "ddmr/foxglove/schema_texts.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ddmr::foxglove {
namespace {

TEST(SchemaTexts, TheIdlIsTheProjectsFileByteForByte) {
  std::ifstream in(DDMR_TELEMETRY_IDL, std::ios::binary);
  ASSERT_TRUE(in) << DDMR_TELEMETRY_IDL;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(telemetry_idl(), text.str());
}

TEST(SchemaTexts, Ros2msgSchemasStartWithTheMessageAndListWhatItUses) {
  const std::string odom(ros2msg_schema("nav_msgs/msg/Odometry"));
  EXPECT_EQ(odom.rfind("std_msgs/Header header\nstring child_frame_id\n", 0), 0u);
  for (const char* used :
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
        "geometry_msgs/Quaternion", "geometry_msgs/Vector3"}) {
    // Built by a stream: GCC 12's -Warray-bounds misreads `string + const char*` here under
    // the asan preset's -O1 (a false positive that -Werror made a failed build).
    std::ostringstream needle;
    needle << std::string(80, '=') << "\nMSG: " << used << "\n";
    EXPECT_NE(odom.find(needle.str()), std::string::npos) << used;
  }
  EXPECT_NE(ros2msg_schema("diagnostic_msgs/msg/DiagnosticArray").find("byte level\n"),
            std::string::npos);
}

TEST(SchemaTexts, AnUnknownTypeIsNamed) {
  try {
    (void)ros2msg_schema("std_msgs/msg/String");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "no ros2msg schema for \"std_msgs/msg/String\"");
  }
}

}  // namespace
}  // namespace ddmr::foxglove
