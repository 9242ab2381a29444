# Written by: ddmr tune --config build/tune-all/variable_pid_start.yaml --controller variable_pid --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 3.55291 -> 3.44427 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.a1 | 13.0142 | 16.4228 |
# | x.a2 | 0.001 | 0.00113688 |
# | x.b1 | 6.2718 | 12.1407 |
# | x.b2 | 0.0001 | 0.000108563 |
# | x.c1 | 0.0682581 | 0.073615 |
# | x.c2 | 0.001 | 0.00138656 |
# | y.a1 | 67.6426 | 70.3142 |
# | y.a2 | 0.001 | 0.00104321 |
# | y.b1 | 118.631 | 124.045 |
# | y.b2 | 0.0001 | 0.00010004 |
# | y.c1 | 2.66278 | 9.30086 |
# | y.c2 | 0.001 | 0.00102521 |
# | theta.a1 | 17.4848 | 14.9612 |
# | theta.a2 | 0.001 | 0.00118084 |
# | theta.b1 | 51.3881 | 35.9676 |
# | theta.b2 | 0.0001 | 0.0001 |
# | theta.c1 | 0.551727 | 0.534232 |
# | theta.c2 | 0.001 | 0.00102076 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 3.5529 | 7.8080 | 579.904 | 33.882 | 27.192 |
# | tuned, training set | 3.4443 | 7.6327 | 579.872 | 33.848 | 27.241 |
# | start, held-out seeds | 3.5529 | 7.8075 | 581.421 | 35.005 | 27.191 |
# | tuned, held-out seeds | 3.4446 | 7.6326 | 581.392 | 34.971 | 27.241 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.131 | 0.329 | 0.283 | 2.630 | 2.630 | 0.939 | 0.086 | 0.0 |
# | motor lag 30 ms | 0.233 | 0.539 | 0.539 | 2.884 | 2.884 | 1.008 | 0.126 | 0.0 |
# | motor lag 80 ms | 0.521 | 1.288 | 1.288 | 7.674 | 7.674 | 3.710 | 0.375 | 0.0 |
# | motor lag 120 ms | 1.165 | 2.909 | 2.909 | 4.607 | 4.607 | 2.042 | 0.708 | 0.0 |
# | latency 0 periods | 0.165 | 0.445 | 0.445 | 1.931 | 1.931 | 1.362 | 0.111 | 0.0 |
# | latency 2 periods | 0.251 | 0.649 | 0.549 | 2.867 | 2.867 | 1.051 | 0.126 | 0.0 |
# | 50 Hz | 0.176 | 0.491 | 0.306 | 4.527 | 4.527 | 1.850 | 0.156 | 0.0 |
# | 200 Hz | 0.131 | 0.342 | 0.293 | 4.982 | 4.982 | 2.107 | 0.169 | 0.0 |
# | start 0.1 m left, +10 deg | 7.633 | 100.286 | 0.282 | 100.285 | 1.753 | 14.240 | 27.241 | 2.0 |
# | start 0.07 m back and right, -10 deg | 7.408 | 99.032 | 0.400 | 99.029 | 3.105 | 13.639 | 11.455 | 2.5 |
# | left wheel +1 % | 0.132 | 0.329 | 0.285 | 280.988 | 280.988 | 155.780 | 9.319 | 0.0 |
# | left -1 %, right +1 % | 0.131 | 0.324 | 0.288 | 581.392 | 581.392 | 320.088 | 20.035 | 0.0 |
# | slip noise 2 % | 0.130 | 0.324 | 0.288 | 44.059 | 44.059 | 29.063 | 1.263 | 0.0 |
# | IMU drift x3 | 0.131 | 0.329 | 0.283 | 7.664 | 7.664 | 2.686 | 0.252 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 1.838 | 4.807 | 4.699 | 5.091 | 5.091 | 1.561 | 1.048 | 0.0 |
# | lag 30 ms, latency 0, 200 Hz, start off | 4.508 | 70.711 | 0.709 | 70.711 | 2.121 | 8.409 | 14.454 | 0.4 |
# 
# Stability bound (docs/tuning.md): smallest delay margin 71.5 ms at the longitudinal loop at e = 0.00 m, v_r = 0.05 m/s (bound 50 ms): kept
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
    -
      - 0.0
      - 0.0
    -
      - 0.6
      - 0.0
    -
      - 0.6
      - 1.0
    -
      - 1.2
      - 1.0
    -
      - 1.2
      - 2.0
    -
      - 0.6
      - 2.0
    -
      - 1.2
      - 3.0
    -
      - -0.6
      - 3.0
    -
      - -0.6
      - 2.0
    -
      - -1.2
      - 2.0
    -
      - -1.2
      - 1.0
    -
      - -0.6
      - 1.0
    -
      - -0.6
      - 0.0
    -
      - -0.6
      - 0.0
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
      a1: 16.422840854718995
      a2: 0.0011368791171078819
      b1: 12.140671180405299
      b2: 0.00010856300391634244
      c1: 0.073614992132109383
      c2: 0.0013865625417752441
    y:
      a1: 70.314156570612425
      a2: 0.0010432062756882529
      b1: 124.0451100974374
      b2: 0.00010004029286152398
      c1: 9.3008622516541024
      c2: 0.0010252056935888697
    theta:
      a1: 14.96118571657906
      a2: 0.0011808406281310251
      b1: 35.967617926836027
      b2: 0.0001
      c1: 0.53423179160190504
      c2: 0.0010207601333370312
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
