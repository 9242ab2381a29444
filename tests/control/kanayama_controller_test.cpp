#include "ddmr/control/kanayama_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ddmr::control {
namespace {

TEST(Kanayama, IsTheLawOf1990) {
  KanayamaController c({10.0, 64.0, 16.0});
  ControllerInput in;
  in.desired = {0.02, 0.01, 0.1};
  in.desired_twist = {0.3, 0.2};
  in.estimate = {0, 0, 0};
  const ControllerOutput out = c.step(in);
  EXPECT_NEAR(out.command.v_m_s, 0.3 * std::cos(0.1) + 10.0 * 0.02, 1e-12);
  EXPECT_NEAR(out.command.omega_rad_s, 0.2 + 0.3 * (64.0 * 0.01 + 16.0 * std::sin(0.1)), 1e-12);
}

}  // namespace
}  // namespace ddmr::control
