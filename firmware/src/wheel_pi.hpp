#ifndef DDMR_FIRMWARE_WHEEL_PI_HPP
#define DDMR_FIRMWARE_WHEEL_PI_HPP

// The wheel-speed loop on the board: feed-forward plus PI on the speed error, output a
// duty in [-1, 1], with the integrator clamped so that it cannot wind up. Portable C++11.

namespace ddmr {
namespace firmware {

struct WheelPi {
  float kp;           ///< duty per rad/s of error
  float ki;           ///< duty per rad of accumulated error
  float feedforward;  ///< duty per rad/s of target (1 / no-load speed at full duty)
  float integral;

  float update(float target_rad_s, float measured_rad_s, float dt_s) {
    const float error = target_rad_s - measured_rad_s;
    integral += ki * error * dt_s;
    if (integral > 0.5f)
      integral = 0.5f;
    if (integral < -0.5f)
      integral = -0.5f;
    float duty = feedforward * target_rad_s + kp * error + integral;
    if (duty > 1.0f)
      duty = 1.0f;
    if (duty < -1.0f)
      duty = -1.0f;
    return duty;
  }
  void reset() { integral = 0.0f; }
};

}  // namespace firmware
}  // namespace ddmr

#endif
