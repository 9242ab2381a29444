#pragma once

#include <cstdint>

namespace ddmr::hal {

/// Status bits reported by the wheel board.
enum SensorStatus : std::uint16_t {
  kStatusImuValid = 1u << 0,        ///< the IMU fields are fresh and checksummed
  kStatusCommandTimeout = 1u << 1,  ///< the board's command watchdog has zeroed the motors
  kStatusMotorFault = 1u << 2,
};

/// One sensor report from the wheel board, decoded: what the controller may steer from.
/// Trivially copyable: it travels through an SPSC queue from the I/O thread to the control
/// thread.
struct SensorFrame {
  std::uint32_t sequence = 0;
  std::uint64_t mcu_time_us = 0;  ///< the board's clock
  std::int64_t left_counts = 0;   ///< cumulative encoder counts
  std::int64_t right_counts = 0;
  double imu_yaw_rad = 0.0;
  double imu_yaw_rate_rad_s = 0.0;
  std::uint16_t status = 0;  ///< SensorStatus bits
  /// The WheelCommand::sequence of the last command the board took (0: none known); the
  /// serial link turns the board's echo of a frame sequence back into it.
  std::uint32_t last_command_sequence = 0;
  std::int64_t host_receive_ns = 0;  ///< CLOCK_MONOTONIC when the host decoded it
  /// CLOCK_MONOTONIC when the board sampled it (its mcu_time_us mapped to the host's clock,
  /// board_clock_map.hpp), never later than host_receive_ns: what the report's age is judged
  /// by, however late the host read it. A backend that models no delay gives the receive
  /// time.
  std::int64_t board_sample_host_ns = 0;
  /// +1 each time the board's counts stopped being one unbroken series with the earlier
  /// ones (a power loss, a reset while the wheels turned): the motion between two epochs was
  /// not measured, so an estimate that spans them is lost. Counts within an epoch are
  /// continuous across stalls, reconnects and resets at rest.
  std::uint32_t odometry_epoch = 0;
  // What a real board measures, and nothing else: a simulated board's ground truth travels
  // beside the frame (ground_truth.hpp), never in it.
};

}  // namespace ddmr::hal
