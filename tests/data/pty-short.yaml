# The short S-bend over the serial HAL, for tests/hal/serial_link_pty_test.sh.
# The device path is replaced per test. link_timeout_s is 0.2 so that the zero command
# follows a stall within 250 ms: last frame + 200 ms + at most one 10 ms period.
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
  link_timeout_s: 0.2
  settle_s: 0.2
hal:
  backend: serial
  serial:
    device: DEVICE
