#include "imu.hpp"

#include "clock.hpp"
#include "uart.hpp"

namespace ddmr {
namespace firmware {

Wt61Parser g_imu;
uint32_t g_last_imu_ms = 0;

void imu_poll() {
  uint8_t b;
  while (g_imu_rx.pop(&b)) {
    if (g_imu.feed(b))
      g_last_imu_ms = millis();
  }
}

}  // namespace firmware
}  // namespace ddmr
