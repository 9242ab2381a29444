# Written by: ddmr tune --config config/sim.yaml --controller variable_pid --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 40.528 -> 8.7103 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.a1 | 12 | 21.7401 |
# | x.a2 | 100 | 8.95429 |
# | x.b1 | 1550 | 36.7953 |
# | x.b2 | 0.1 | 0.0372678 |
# | x.c1 | 0.3 | 0.128695 |
# | x.c2 | 144 | 417.242 |
# | y.a1 | 12 | 20.4912 |
# | y.a2 | 100 | 10.2751 |
# | y.b1 | 1550 | 2989.37 |
# | y.b2 | 0.1 | 0.903294 |
# | y.c1 | 0.3 | 0.620367 |
# | y.c2 | 144 | 496.612 |
# | theta.a1 | 12 | 109.826 |
# | theta.a2 | 100 | 3.40337 |
# | theta.b1 | 1550 | 112.88 |
# | theta.b2 | 0.1 | 0.00399085 |
# | theta.c1 | 0.3 | 0.0789842 |
# | theta.c2 | 144 | 33.1396 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 40.5280 | 47.9430 | 586.078 | 46.166 | 28.112 |
# | tuned, training set | 8.7103 | 15.0054 | 579.815 | 35.273 | 19.983 |
# | start, held-out seeds | 38.2302 | 46.4893 | 594.342 | 46.659 | 30.099 |
# | tuned, held-out seeds | 9.1925 | 18.0235 | 581.333 | 36.473 | 20.039 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.102 | 0.244 | 0.236 | 2.634 | 2.634 | 0.935 | 0.085 | 0.0 |
# | motor lag 30 ms | 0.182 | 0.425 | 0.425 | 2.832 | 2.832 | 1.006 | 0.108 | 0.0 |
# | motor lag 80 ms | 0.357 | 0.920 | 0.920 | 7.808 | 7.808 | 3.696 | 0.285 | 0.0 |
# | motor lag 120 ms | 0.752 | 1.924 | 1.924 | 4.519 | 4.519 | 1.966 | 0.332 | 0.0 |
# | latency 0 periods | 0.138 | 0.376 | 0.376 | 1.933 | 1.933 | 1.360 | 0.074 | 0.0 |
# | latency 2 periods | 9.817 | 6.397 | 5.728 | 8.163 | 8.163 | 3.551 | 4.431 | 24.7 |
# | 50 Hz | 9.985 | 4.976 | 4.976 | 7.897 | 7.897 | 3.040 | 3.354 | 31.3 |
# | 200 Hz | 0.117 | 0.279 | 0.270 | 4.992 | 4.992 | 2.106 | 0.167 | 0.0 |
# | start 0.1 m left, +10 deg | 13.775 | 102.554 | 2.159 | 102.556 | 1.982 | 21.070 | 15.653 | 5.4 |
# | start 0.07 m back and right, -10 deg | 13.331 | 99.032 | 5.178 | 99.029 | 5.143 | 18.740 | 10.001 | 5.5 |
# | left wheel +1 % | 0.103 | 0.244 | 0.238 | 281.002 | 281.002 | 155.775 | 9.319 | 0.0 |
# | left -1 %, right +1 % | 0.102 | 0.244 | 0.240 | 581.333 | 581.333 | 320.085 | 20.039 | 0.0 |
# | slip noise 2 % | 0.104 | 0.250 | 0.240 | 44.051 | 44.051 | 29.056 | 1.251 | 0.0 |
# | IMU drift x3 | 0.103 | 0.250 | 0.241 | 7.678 | 7.678 | 2.688 | 0.249 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 18.023 | 16.564 | 16.564 | 17.576 | 17.576 | 6.418 | 11.443 | 36.5 |
# | lag 30 ms, latency 0, 200 Hz, start off | 6.710 | 70.711 | 1.260 | 70.711 | 2.051 | 12.073 | 5.589 | 0.1 |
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
  kind: variable_pid
  prediction:
    latency_s: 0.01
    motor_time_constant_s: 0.05
  variable_pid:
    x:
      a1: 21.740085639626773
      a2: 8.9542863984827221
      b1: 36.795324130357372
      b2: 0.037267818315406688
      c1: 0.12869523983819728
      c2: 417.24227245873294
    y:
      a1: 20.491187029392012
      a2: 10.275117321991301
      b1: 2989.3706095194448
      b2: 0.9032937112031495
      c1: 0.62036708702194832
      c2: 496.61203829745472
    theta:
      a1: 109.82629451630596
      a2: 3.403371829544521
      b1: 112.87970045917325
      b2: 0.0039908468740425702
      c1: 0.078984218165082984
      c2: 33.139578603230511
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
