#pragma once

#include <stdexcept>
#include <string>

namespace ddmr::trajectory {

/// Thrown at construction time when a curve or profile cannot be built from its input
/// (too few points, a non-positive weight, bad knots, NaN or inf). Never thrown by the
/// evaluation calls, which are noexcept once a curve exists.
class CurveError : public std::invalid_argument {
 public:
  explicit CurveError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace ddmr::trajectory
