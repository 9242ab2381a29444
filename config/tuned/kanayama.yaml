# Written by: ddmr tune --config config/sim.yaml --controller kanayama --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 4.65833 -> 3.58439 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | kx_1_s | 10 | 18.6205 |
# | ky_1_m2 | 64 | 419.784 |
# | ktheta_1_m | 16 | 65.2759 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 4.6583 | 8.8103 | 580.408 | 34.436 | 20.062 |
# | tuned, training set | 3.5844 | 7.9408 | 579.959 | 33.865 | 29.289 |
# | start, held-out seeds | 4.6584 | 8.8095 | 581.925 | 35.560 | 20.119 |
# | tuned, held-out seeds | 3.5844 | 7.9421 | 581.479 | 34.986 | 29.287 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.146 | 0.367 | 0.262 | 2.626 | 2.626 | 0.936 | 0.096 | 0.0 |
# | motor lag 30 ms | 0.253 | 0.526 | 0.526 | 2.898 | 2.898 | 1.009 | 0.174 | 0.0 |
# | motor lag 80 ms | 0.540 | 1.235 | 1.235 | 7.643 | 7.643 | 3.714 | 0.442 | 0.0 |
# | motor lag 120 ms | 1.166 | 2.805 | 2.805 | 4.607 | 4.607 | 2.051 | 0.764 | 0.0 |
# | latency 0 periods | 0.172 | 0.441 | 0.441 | 1.934 | 1.934 | 1.364 | 0.138 | 0.0 |
# | latency 2 periods | 0.266 | 0.642 | 0.533 | 2.873 | 2.873 | 1.051 | 0.166 | 0.0 |
# | 50 Hz | 0.183 | 0.480 | 0.284 | 4.516 | 4.516 | 1.846 | 0.164 | 0.0 |
# | 200 Hz | 0.136 | 0.356 | 0.295 | 4.982 | 4.982 | 2.106 | 0.172 | 0.0 |
# | start 0.1 m left, +10 deg | 7.942 | 100.510 | 0.267 | 100.508 | 1.759 | 14.296 | 29.287 | 3.4 |
# | start 0.07 m back and right, -10 deg | 7.561 | 99.017 | 0.260 | 99.013 | 3.106 | 13.750 | 16.386 | 3.0 |
# | left wheel +1 % | 0.148 | 0.362 | 0.261 | 281.045 | 281.045 | 155.797 | 9.333 | 0.0 |
# | left -1 %, right +1 % | 0.186 | 0.367 | 0.274 | 581.479 | 581.479 | 320.100 | 20.063 | 0.0 |
# | slip noise 2 % | 0.146 | 0.367 | 0.263 | 44.040 | 44.040 | 29.049 | 1.266 | 0.0 |
# | IMU drift x3 | 0.146 | 0.367 | 0.263 | 7.661 | 7.661 | 2.684 | 0.252 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 1.795 | 4.658 | 4.544 | 5.019 | 5.019 | 1.562 | 1.010 | 0.0 |
# | lag 30 ms, latency 0, 200 Hz, start off | 4.945 | 70.711 | 0.684 | 70.711 | 2.135 | 8.465 | 18.790 | 2.3 |
# 
# Stability bound (docs/tuning.md): smallest delay margin 50.5 ms at the lateral loop at e = 0.00 m, v_r = 0.30 m/s (bound 50 ms): kept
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
  prediction:
    latency_s: 0.01
    motor_time_constant_s: 0.05
  kanayama:
    kx_1_s: 18.620470942815718
    ky_1_m2: 419.78362200266889
    ktheta_1_m: 65.275913841383485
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
