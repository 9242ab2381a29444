#include "ddmr/control/stability_bound.hpp"

#include <cstdio>
#include <stdexcept>

#include "ddmr/control/controller_registry.hpp"
#include "ddmr/control/stability_margin.hpp"

namespace ddmr::control {

bool StabilityCheck::within_bound() const noexcept {
  return !known || (stable && delay_margin_s >= kRequiredDelay_s);
}

StabilityCheck check_stability(const ControllerConfig& config, double v_max_m_s,
                               double motor_time_constant_s) {
  const ControllerDescriptor* d = find_controller(config.kind);
  if (d == nullptr) {
    throw std::invalid_argument("no controller '" + config.kind + "'");
  }
  StabilityCheck out;
  if (!d->linearise) {
    return out;
  }
  out.known = true;
  out.stable = true;
  out.delay_margin_s = 1e9;
  const auto note = [&](const LoopMargins& m, const char* loop, double e, double v) {
    out.stable = out.stable && m.stable_without_delay;
    const double margin = m.stable_without_delay ? m.delay_margin_s : 0.0;
    if (margin < out.delay_margin_s) {
      out.delay_margin_s = margin;
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s loop at e = %.2f m, v_r = %.2f m/s", loop, e, v);
      out.where = buf;
    }
  };
  constexpr int kErrors = 15;
  constexpr int kSpeeds = 5;
  for (int i = 0; i <= kErrors; ++i) {
    const double e = kMaxScheduleError_m * i / kErrors;
    for (int j = 0; j <= kSpeeds; ++j) {
      const double v = kSlowestReference_m_s + (v_max_m_s - kSlowestReference_m_s) * j / kSpeeds;
      const LinearisedLoops l = d->linearise(config, e, v);
      const LoopPlant plant{motor_time_constant_s, l.derivative_filter_tau_s};
      note(longitudinal_margins(l.x, plant), "longitudinal", e, v);
      note(lateral_margins(l.y, l.theta, v, plant), "lateral", e, v);
    }
  }
  return out;
}

}  // namespace ddmr::control
