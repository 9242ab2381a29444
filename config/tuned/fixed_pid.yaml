# Written by: ddmr tune --config config/sim.yaml --controller fixed_pid --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 54.524 -> 3.5405 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.kp | 12 | 11.5978 |
# | x.ki | 1550 | 4.17981 |
# | x.kd | 0.3 | 0.285118 |
# | y.kp | 12 | 49.6964 |
# | y.ki | 1550 | 75.7523 |
# | y.kd | 0.3 | 0.55893 |
# | theta.kp | 12 | 14.6872 |
# | theta.ki | 1550 | 32.6652 |
# | theta.kd | 0.3 | 0.388443 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 54.5240 | 64.6703 | 610.069 | 53.433 | 34.256 |
# | tuned, training set | 3.5405 | 7.6672 | 579.927 | 33.893 | 24.379 |
# | start, held-out seeds | 49.6198 | 62.6158 | 619.551 | 52.816 | 34.452 |
# | tuned, held-out seeds | 3.5407 | 7.6674 | 581.447 | 35.017 | 24.378 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.157 | 0.409 | 0.311 | 2.623 | 2.623 | 0.939 | 0.089 | 0.0 |
# | motor lag 30 ms | 0.283 | 0.643 | 0.643 | 2.963 | 2.963 | 1.015 | 0.145 | 0.0 |
# | motor lag 80 ms | 0.638 | 1.568 | 1.568 | 7.630 | 7.630 | 3.714 | 0.408 | 0.0 |
# | motor lag 120 ms | 1.433 | 3.620 | 3.620 | 4.935 | 4.935 | 2.109 | 0.783 | 0.0 |
# | latency 0 periods | 0.175 | 0.455 | 0.455 | 1.932 | 1.932 | 1.361 | 0.118 | 0.0 |
# | latency 2 periods | 0.288 | 0.690 | 0.632 | 2.870 | 2.870 | 1.056 | 0.148 | 0.0 |
# | 50 Hz | 0.197 | 0.507 | 0.393 | 4.496 | 4.496 | 1.851 | 0.160 | 0.0 |
# | 200 Hz | 0.142 | 0.374 | 0.291 | 4.972 | 4.972 | 2.107 | 0.169 | 0.0 |
# | start 0.1 m left, +10 deg | 7.667 | 100.251 | 0.310 | 100.251 | 1.775 | 14.540 | 24.378 | 1.4 |
# | start 0.07 m back and right, -10 deg | 7.408 | 99.032 | 0.470 | 99.029 | 3.095 | 13.567 | 11.790 | 2.6 |
# | left wheel +1 % | 0.157 | 0.409 | 0.304 | 280.963 | 280.963 | 155.783 | 9.319 | 0.0 |
# | left -1 %, right +1 % | 0.156 | 0.404 | 0.310 | 581.447 | 581.447 | 320.091 | 20.036 | 0.0 |
# | slip noise 2 % | 0.157 | 0.409 | 0.310 | 44.064 | 44.064 | 29.067 | 1.266 | 0.0 |
# | IMU drift x3 | 0.157 | 0.409 | 0.311 | 7.661 | 7.661 | 2.688 | 0.252 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 2.125 | 5.531 | 5.462 | 5.735 | 5.735 | 1.724 | 1.103 | 0.0 |
# | lag 30 ms, latency 0, 200 Hz, start off | 4.672 | 70.711 | 0.916 | 70.711 | 2.241 | 8.655 | 11.953 | 0.4 |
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
  prediction:
    latency_s: 0.01
    motor_time_constant_s: 0.05
  fixed_pid:
    x:
      kp: 11.597790623227615
      ki: 4.1798065477943096
      kd: 0.28511842534189841
    y:
      kp: 49.696413202624441
      ki: 75.75231557314163
      kd: 0.55892976106593517
    theta:
      kp: 14.687169253206909
      ki: 32.665184299059199
      kd: 0.38844336990646017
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
