# Written by: ddmr tune --config config/sim.yaml --controller fixed_pid --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 74.524 -> 3.55274 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.kp | 12 | 13.0142 |
# | x.ki | 1550 | 6.2718 |
# | x.kd | 0.3 | 0.0682581 |
# | y.kp | 12 | 67.6426 |
# | y.ki | 1550 | 118.631 |
# | y.kd | 0.3 | 2.66278 |
# | theta.kp | 12 | 17.4848 |
# | theta.ki | 1550 | 51.3881 |
# | theta.kd | 0.3 | 0.551727 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 74.5240 | 64.6703 | 610.069 | 53.433 | 34.256 |
# | tuned, training set | 3.5527 | 7.8073 | 579.904 | 33.882 | 27.193 |
# | start, held-out seeds | 69.6198 | 62.6158 | 619.551 | 52.816 | 34.452 |
# | tuned, held-out seeds | 3.5528 | 7.8066 | 581.422 | 35.005 | 27.193 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.144 | 0.382 | 0.322 | 2.626 | 2.626 | 0.939 | 0.085 | 0.0 |
# | motor lag 30 ms | 0.254 | 0.625 | 0.625 | 2.924 | 2.924 | 1.011 | 0.118 | 0.0 |
# | motor lag 80 ms | 0.589 | 1.553 | 1.553 | 7.629 | 7.629 | 3.706 | 0.365 | 0.0 |
# | motor lag 120 ms | 1.316 | 3.535 | 3.535 | 4.881 | 4.881 | 2.066 | 0.616 | 0.0 |
# | latency 0 periods | 0.177 | 0.489 | 0.489 | 1.931 | 1.931 | 1.361 | 0.108 | 0.0 |
# | latency 2 periods | 0.273 | 0.727 | 0.643 | 2.867 | 2.867 | 1.051 | 0.119 | 0.0 |
# | 50 Hz | 0.189 | 0.530 | 0.365 | 4.507 | 4.507 | 1.848 | 0.151 | 0.0 |
# | 200 Hz | 0.140 | 0.376 | 0.310 | 4.975 | 4.975 | 2.106 | 0.169 | 0.0 |
# | start 0.1 m left, +10 deg | 7.807 | 100.284 | 0.303 | 100.284 | 1.767 | 14.221 | 27.193 | 2.9 |
# | start 0.07 m back and right, -10 deg | 7.494 | 99.032 | 0.664 | 99.029 | 3.101 | 13.725 | 10.552 | 2.4 |
# | left wheel +1 % | 0.144 | 0.382 | 0.319 | 280.974 | 280.974 | 155.780 | 9.319 | 0.0 |
# | left -1 %, right +1 % | 0.145 | 0.388 | 0.322 | 581.422 | 581.422 | 320.089 | 20.036 | 0.0 |
# | slip noise 2 % | 0.144 | 0.382 | 0.322 | 44.055 | 44.055 | 29.062 | 1.259 | 0.0 |
# | IMU drift x3 | 0.144 | 0.382 | 0.322 | 7.663 | 7.663 | 2.687 | 0.252 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 2.006 | 5.595 | 5.503 | 5.766 | 5.766 | 1.650 | 0.855 | 0.0 |
# | lag 30 ms, latency 0, 200 Hz, start off | 4.700 | 70.711 | 0.855 | 70.711 | 2.191 | 8.775 | 10.641 | 0.4 |
# 
# Stability bound (docs/tuning.md): smallest delay margin 70.3 ms at the lateral loop at e = 0.00 m, v_r = 0.30 m/s (bound 50 ms): kept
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
      kp: 13.014239630359194
      ki: 6.2717978324699368
      kd: 0.068258107523426995
    y:
      kp: 67.642561629067771
      ki: 118.63124505114382
      kd: 2.6627786454097562
    theta:
      kp: 17.484815133236992
      ki: 51.38806138530655
      kd: 0.55172670683121716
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
