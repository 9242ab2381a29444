#pragma once

namespace ddmr::kinematics {

/// Pose of the robot's reference point G in the world frame (paper Fig. 1).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

/// Body twist: forward speed V_G and yaw rate theta-dot (eq. 1).
struct Twist {
  double v_m_s = 0.0;
  double omega_rad_s = 0.0;
};

/// Wheel angular speeds. The paper's omega_1 is the left wheel and omega_2 the right.
struct WheelSpeeds {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

}  // namespace ddmr::kinematics
