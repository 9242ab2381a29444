# Written by: ddmr tune --config config/sim.yaml --controller kanayama --plant realistic --budget 1500 --starts 3 --seed 1
# Cost 29.8377 -> 28.9724 over 6 perturbed plants (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | kx_1_s | 10 | 17.7973 |
# | ky_1_m2 | 64 | 0.1 |
# | ktheta_1_m | 16 | 215.942 |
# 
# | | cost | worst e_max (mm) | mean e_rms (mm) | worst heading (deg) |
# |---|---:|---:|---:|---:|
# | start, training plants | 29.8377 | 118.270 | 32.931 | 5.636 |
# | tuned, training plants | 28.9724 | 118.532 | 32.430 | 4.541 |
# | start, held-out plants | 29.5215 | 113.839 | 32.485 | 5.614 |
# | tuned, held-out plants | 28.5318 | 114.106 | 31.914 | 4.448 |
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
  kind: kanayama
  kanayama:
    kx_1_s: 17.797263617129374
    ky_1_m2: 0.10000000000000001
    ktheta_1_m: 215.94199898322776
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
