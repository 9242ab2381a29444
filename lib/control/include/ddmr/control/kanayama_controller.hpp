#pragma once

// Kanayama, Kimura, Miyazaki & Noguchi (1990), "A stable tracking control method for an
// autonomous mobile robot": v = v_r cos e_theta + K_x e_x,
// omega = omega_r + v_r (K_y e_y + K_theta sin e_theta). Lyapunov-stable for v_r > 0.

#include "ddmr/control/controller.hpp"
#include "ddmr/control/controller_descriptor.hpp"

namespace ddmr::control {

struct KanayamaConfig {
  double kx_1_s = 10.0;      ///< K_x
  double ky_1_m2 = 64.0;     ///< K_y
  double ktheta_1_m = 16.0;  ///< K_theta = 2 sqrt(K_y): critical damping of the lateral error
};

class KanayamaController final : public Controller {
 public:
  explicit KanayamaController(const KanayamaConfig& config) noexcept : config_(config) {}
  void reset() noexcept override {}
  [[nodiscard]] ControllerOutput step(const ControllerInput& in) noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return "kanayama"; }

 private:
  KanayamaConfig config_;
};

/// "kanayama": controller.kanayama.{kx_1_s, ky_1_m2, ktheta_1_m}, all tuned.
[[nodiscard]] ControllerDescriptor kanayama_descriptor();

}  // namespace ddmr::control
