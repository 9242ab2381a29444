# Written by: ddmr tune --config config/sim.yaml --controller kanayama --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 4.65833 -> 3.57859 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | kx_1_s | 10 | 19.7839 |
# | ky_1_m2 | 64 | 465.383 |
# | ktheta_1_m | 16 | 72.3811 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 4.6583 | 8.8103 | 580.408 | 34.436 | 20.062 |
# | tuned, training set | 3.5786 | 7.9418 | 579.951 | 33.866 | 29.583 |
# | start, held-out seeds | 4.6584 | 8.8095 | 581.925 | 35.560 | 20.119 |
# | tuned, held-out seeds | 3.5789 | 7.9422 | 581.468 | 34.988 | 29.582 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.141 | 0.362 | 0.257 | 2.630 | 2.630 | 0.937 | 0.095 | 0.0 |
# | motor lag 30 ms | 0.240 | 0.508 | 0.508 | 2.891 | 2.891 | 1.007 | 0.159 | 0.0 |
# | motor lag 80 ms | 0.507 | 1.179 | 1.179 | 7.656 | 7.656 | 3.712 | 0.409 | 0.0 |
# | motor lag 120 ms | 1.093 | 2.670 | 2.670 | 4.562 | 4.562 | 2.033 | 0.699 | 0.0 |
# | latency 0 periods | 0.167 | 0.433 | 0.433 | 1.932 | 1.932 | 1.363 | 0.132 | 0.0 |
# | latency 2 periods | 0.254 | 0.627 | 0.511 | 2.872 | 2.872 | 1.049 | 0.153 | 0.0 |
# | 50 Hz | 0.174 | 0.469 | 0.274 | 4.526 | 4.526 | 1.849 | 0.162 | 0.0 |
# | 200 Hz | 0.133 | 0.351 | 0.296 | 4.987 | 4.987 | 2.106 | 0.171 | 0.0 |
# | start 0.1 m left, +10 deg | 7.942 | 100.516 | 0.255 | 100.513 | 1.757 | 14.276 | 29.582 | 3.5 |
# | start 0.07 m back and right, -10 deg | 7.548 | 99.017 | 0.257 | 99.013 | 3.110 | 13.729 | 16.421 | 3.0 |
# | left wheel +1 % | 0.143 | 0.356 | 0.262 | 281.041 | 281.041 | 155.794 | 9.333 | 0.0 |
# | left -1 %, right +1 % | 0.180 | 0.356 | 0.270 | 581.468 | 581.468 | 320.098 | 20.059 | 0.0 |
# | slip noise 2 % | 0.141 | 0.356 | 0.252 | 44.043 | 44.043 | 29.051 | 1.266 | 0.0 |
# | IMU drift x3 | 0.140 | 0.356 | 0.255 | 7.666 | 7.666 | 2.685 | 0.252 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 1.708 | 4.498 | 4.370 | 4.869 | 4.869 | 1.525 | 0.933 | 0.0 |
# | lag 30 ms, latency 0, 200 Hz, start off | 5.044 | 70.711 | 0.657 | 70.711 | 2.122 | 8.592 | 19.523 | 2.5 |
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
    kx_1_s: 19.783870458979287
    ky_1_m2: 465.38333307858227
    ktheta_1_m: 72.381090477278704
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
