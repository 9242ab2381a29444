#pragma once

// The paper's Table I (A1..A14, with A13 = A14), shared by the trajectory tests.

#include <Eigen/Core>
#include <vector>

namespace ddmr::trajectory::test {

inline const std::vector<Eigen::Vector2d>& table_one() {
  static const std::vector<Eigen::Vector2d> points{
      {0, 0},    {0.6, 0},  {0.6, 1},  {1.2, 1},  {1.2, 2},  {0.6, 2},  {1.2, 3},
      {-0.6, 3}, {-0.6, 2}, {-1.2, 2}, {-1.2, 1}, {-0.6, 1}, {-0.6, 0}, {-0.6, 0}};
  return points;
}

}  // namespace ddmr::trajectory::test
