#include "ddmr/runtime/hal_backends.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

// `ddmr run` chooses its HAL backend through one registry, by the name hal.backend gives.

namespace ddmr::runtime {
namespace {

TEST(HalBackends, EveryNameTheConfigAcceptsBuildsABackendOfThatName) {
  ASSERT_EQ(hal_backends().backends().size(), scenario::HalConfig::kBackends.size());
  scenario::Scenario s;
  s.hal.device = "/nonexistent/ttyACM9";  // the serial backend is built, never opened
  for (const std::string_view name : scenario::HalConfig::kBackends) {
    s.hal.backend = std::string(name);
    const auto link = make_link({s, {}});
    ASSERT_NE(link, nullptr) << name;
    EXPECT_EQ(link->name(), name);
  }
}

TEST(HalBackends, AnUnknownNameIsAnErrorNamingTheRegisteredOnes) {
  scenario::Scenario s;
  s.hal.backend = "can";
  try {
    (void)make_link({s, {}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("no backend named \"can\" (registered: simulated, serial)"),
        std::string::npos)
        << e.what();
  }
}

TEST(HalBackends, OnlyTheSimulatedBoardHasAGroundTruth) {
  scenario::Scenario s;
  s.hal.backend = std::string(scenario::HalConfig::kSimulated);
  const auto link = make_link({s, {0.5, -0.25, 0.1}});
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  hal::SensorFrame f;
  ASSERT_TRUE(link->read_sensor(f, 1'000'000'000));
  hal::GroundTruth truth;
  ASSERT_TRUE(link->read_ground_truth(truth));
  EXPECT_TRUE(truth.valid);
  EXPECT_EQ(truth.sequence, f.sequence);
  EXPECT_NEAR(truth.pose.x_m, 0.5, 1e-9);  // at rest where the run starts
  EXPECT_NEAR(truth.pose.y_m, -0.25, 1e-9);
  link->close();

  s.hal.backend = std::string(scenario::HalConfig::kSerial);
  const auto serial = make_link({s, {}});
  EXPECT_FALSE(serial->read_ground_truth(truth));
}

}  // namespace
}  // namespace ddmr::runtime
