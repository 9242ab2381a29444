# Firmware in the loop (tests/firmware/firmware_in_the_loop_test.sh): the first five points
# of Table I (A1-A5, an S-bend of ~2.6 m) over the serial HAL to the real firmware in simavr.
# The device path is replaced per test. Kanayama, because Table II's gains drive the wheels
# into saturation at 100 Hz (docs/results.md); the test is of the firmware and the link.
robot:
  wheel_radius_m: 0.0475
  wheel_separation_m: 0.3
  wheel_speed_max_rad_s: 10.0
  wheel_accel_max_rad_s2: 40.0
  encoder_counts_per_rev: 28000
trajectory:
  mode: control_points
  degree: 3
  points: [[0.0, 0.0], [0.6, 0.0], [0.6, 1.0], [1.2, 1.0], [1.2, 2.0]]
profile:
  kind: limited
  v_max_m_s: 0.3
controller:
  kind: kanayama
# The control rate, for `ddmr sim` and `ddmr run` alike (Hz).
control_rate_hz: 100

run:
  status_period_s: 0.5
  link_timeout_s: 0.2
  settle_s: 0.5
telemetry:
  dds: false
hal:
  backend: serial
  serial:
    device: DEVICE
    hello_timeout_s: 3.0
