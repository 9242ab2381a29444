#pragma once

// The covariance of a planar pose estimate (x, y, theta): the six distinct entries of the
// symmetric 3x3, in the estimate's frame (the world frame of the pose). Plain data: it is
// copied through the control thread's queues, the CSV, DDS and the web view.

namespace ddmr::estimation {

struct PoseCovariance {
  double xx_m2 = 0.0;
  double xy_m2 = 0.0;
  double yy_m2 = 0.0;
  double x_theta_m_rad = 0.0;
  double y_theta_m_rad = 0.0;
  double theta_theta_rad2 = 0.0;
};

}  // namespace ddmr::estimation
