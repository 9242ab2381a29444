# The short S-bend over the serial HAL with the product's link thresholds (degraded 50 ms,
# lost 250 ms), for tests/hal/fault_matrix_test.sh. The device path is replaced per test.
robot:
  wheel_radius_m: 0.0475
  wheel_separation_m: 0.3
trajectory:
  degree: 3
  points: [[0, 0], [0.3, 0], [0.5, 0.2], [0.7, 0.2], [1.0, 0.2]]
profile:
  kind: limited
controller:
  kind: kanayama
# The control rate, for `ddmr sim` and `ddmr run` alike (Hz).
control_rate_hz: 100

run:
  status_period_s: 0.5
  settle_s: 0.2
  max_outage_s: 30
hal:
  backend: serial
  serial:
    device: DEVICE
telemetry:
  dds: false
