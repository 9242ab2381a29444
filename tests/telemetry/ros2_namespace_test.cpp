// Each robot's ROS 2 names, against ROS 2's rules for names (the design article "Topic and
// Service names", and rmw_validate_full_topic_name / rmw_validate_namespace): only
// alphanumerics, '_' and '/' separators; no token begins with a digit; no "//" and no "__";
// not ending in '/'; at most 247 characters (RMW_TOPIC_MAX_NAME_LENGTH, 255 - 8).

#include "ddmr/telemetry/ros2_namespace.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <random>
#include <string>

#include "ddmr/scenario/robot_id.hpp"

namespace ddmr::telemetry {
namespace {

/// Why `name` (a full ROS 2 topic name, "/a/b") is not valid; empty when it is.
std::string ros2_name_problem(const std::string& name) {
  if (name.empty() || name[0] != '/') {
    return "not absolute";
  }
  if (name.size() > 247) {
    return "too long";
  }
  if (name.back() == '/') {
    return "ends with /";
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '/') {
      return std::string("character ") + std::string(1, c);
    }
    if (i > 0 && (c == '/' || c == '_') && name[i - 1] == c) {
      return std::string("repeated ") + std::string(1, c);
    }
    if (name[i - (i > 0 ? 1 : 0)] == '/' && std::isdigit(static_cast<unsigned char>(c)) != 0) {
      return "a token starts with a digit";
    }
  }
  return {};
}

std::string ros2_topic(const TopicSpec& t, const std::string& robot_id) {
  return topic_name(t, robot_id).substr(2);  // without rmw's "rt" prefix
}

TEST(Ros2Namespace, AValidTokenIsTheRobotIdItself) {
  for (const char* id : {"ddmr", "pi", "robot_01", "Robot7", "_x"}) {
    EXPECT_EQ(ros2_namespace(id), id);
  }
  EXPECT_EQ(topic_name(topic(TopicId::kRos2Odometry), "pi"), "rt/pi/odom");
  EXPECT_EQ(topic_name(topic(TopicId::kRos2ReferencePose), "pi"), "rt/pi/reference_pose");
  EXPECT_EQ(ros2_frame("pi", "odom"), "pi/odom");
  EXPECT_EQ(ros2_frame("pi", "base_link"), "pi/base_link");
}

TEST(Ros2Namespace, WhatRos2NamesCannotHoldIsMapped) {
  EXPECT_EQ(ros2_namespace("robot-01"), "robot_01");  // scripts/fleet-sim's ids
  EXPECT_EQ(ros2_namespace("lab.pi-3"), "lab_pi_3");
  EXPECT_EQ(ros2_namespace("a--b"), "a_b");
  EXPECT_EQ(ros2_namespace("a_-b"), "a_b");
  EXPECT_EQ(ros2_namespace("7up"), "_7up");
  EXPECT_EQ(ros2_namespace("-"), "_");
  EXPECT_EQ(topic_name(topic(TopicId::kRos2Odometry), "robot-01"), "rt/robot_01/odom");
  EXPECT_EQ(ros2_frame("robot-01", "base_link"), "robot_01/base_link");
}

TEST(Ros2Namespace, TheDdmrTopicsKeepTheirNames) {
  EXPECT_EQ(topic_name(topic(TopicId::kRobotState), "robot-01"), "ddmr/robot_state");
}

TEST(Ros2Namespace, EveryValidRobotIdGivesValidRos2Names) {
  const std::string chars = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.";
  std::mt19937 rng(27);
  for (int n = 0; n < 5000; ++n) {
    std::string id(1 + rng() % 12, 'a');
    for (char& c : id) {
      c = chars[rng() % chars.size()];
    }
    ASSERT_TRUE(scenario::robot_id_problem(id).empty()) << id;
    for (const TopicSpec& t : kTopics) {
      if (t.family == TopicFamily::kRos2) {
        EXPECT_EQ(ros2_name_problem(ros2_topic(t, id)), "") << id << " " << ros2_topic(t, id);
      }
    }
    std::string frame = ros2_frame(id, "base_link");
    frame.insert(frame.begin(), '/');
    EXPECT_EQ(ros2_name_problem(frame), "") << id;
  }
}

TEST(Ros2Namespace, AnIdTooLongForRos2IsSaid) {
  const std::string longest(255, 'r');  // the robot-id rule's longest
  ASSERT_TRUE(scenario::robot_id_problem(longest).empty());
  EXPECT_NE(ros2_name_problem(ros2_topic(topic(TopicId::kRos2ReferencePose), longest)), "");
  EXPECT_NE(ros2_names_problem(longest).find("more than ROS 2's 247"), std::string::npos);
  const std::string fits(247 - std::string("//reference_pose").size(), 'r');
  EXPECT_EQ(ros2_name_problem(ros2_topic(topic(TopicId::kRos2ReferencePose), fits)), "");
  EXPECT_EQ(ros2_names_problem(fits), "");
  EXPECT_NE(ros2_names_problem(fits + "r"), "");
}

}  // namespace
}  // namespace ddmr::telemetry
