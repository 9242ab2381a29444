# Written by: ddmr tune --config config/sim.yaml --controller fixed_pid --plant realistic --budget 1500 --starts 3 --seed 1
# Cost 54.5974 -> 28.981 over 6 perturbed plants (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.kp | 12 | 19.2019 |
# | x.ki | 1550 | 2.36902 |
# | x.kd | 0.3 | 0.67917 |
# | y.kp | 12 | 173.433 |
# | y.ki | 1550 | 12.1314 |
# | y.kd | 0.3 | 5.92814 |
# | theta.kp | 12 | 7.36215 |
# | theta.ki | 1550 | 300.339 |
# | theta.kd | 0.3 | 2.84394 |
# 
# | | cost | worst e_max (mm) | mean e_rms (mm) | worst heading (deg) |
# |---|---:|---:|---:|---:|
# | start, training plants | 54.5974 | 142.920 | 48.779 | 27.363 |
# | tuned, training plants | 28.9810 | 118.635 | 32.431 | 4.617 |
# | start, held-out plants | 53.1199 | 144.688 | 47.757 | 26.558 |
# | tuned, held-out plants | 28.5104 | 114.200 | 31.910 | 4.482 |
robot:
  wheel_radius_m: 0.0475
  wheel_separation_m: 0.3
  wheel_speed_max_rad_s: 10.0
  wheel_accel_max_rad_s2: 40.0
  encoder_counts_per_rev: 28000
trajectory:
  mode: control_points
  degree: 3
  points:
    - [0.0, 0.0]
    - [0.6, 0.0]
    - [0.6, 1.0]
    - [1.2, 1.0]
    - [1.2, 2.0]
    - [0.6, 2.0]
    - [1.2, 3.0]
    - [-0.6, 3.0]
    - [-0.6, 2.0]
    - [-1.2, 2.0]
    - [-1.2, 1.0]
    - [-0.6, 1.0]
    - [-0.6, 0.0]
    - [-0.6, 0.0]
profile:
  kind: limited
  v_max_m_s: 0.3
controller:
  kind: fixed_pid
  fixed_pid:
    x:
      kp: 19.201933759376825
      ki: 2.369021674798923
      kd: 0.6791695994180128
    y:
      kp: 173.43286372693035
      ki: 12.131417574969724
      kd: 5.9281350919375786
    theta:
      kp: 7.3621480586555634
      ki: 300.33911039360487
      kd: 2.8439436170597725
# The control rate, for `ddmr sim` and `ddmr run` alike (Hz).
control_rate_hz: 100

plant:
  kind: realistic
  seed: 1
run:
  control_priority: 80
  control_cpu: 1
hal:
  backend: simulated
  simulated:
    report_rate_hz: 200
    link_latency_s: 0.002
