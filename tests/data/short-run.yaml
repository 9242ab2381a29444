# A short S-bend (about 1.1 m, 5 s on the limited profile) for the `ddmr run` tests.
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

plant:
  kind: realistic
run:
  status_period_s: 0.5
  settle_s: 0.2
