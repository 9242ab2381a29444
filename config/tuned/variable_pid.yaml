# Written by: ddmr tune --config config/sim.yaml --controller variable_pid --plant realistic --budget 1200 --starts 3 --search-seed 1 --set robust
# Cost 60.528 -> 31.6639 over 16 simulated robots (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.a1 | 12 | 36.4551 |
# | x.a2 | 100 | 4.07339 |
# | x.b1 | 1550 | 33.3688 |
# | x.b2 | 0.1 | 0.110174 |
# | x.c1 | 0.3 | 1.59895 |
# | x.c2 | 144 | 413.426 |
# | y.a1 | 12 | 97.8479 |
# | y.a2 | 100 | 0.0690052 |
# | y.b1 | 1550 | 625.719 |
# | y.b2 | 0.1 | 0.73147 |
# | y.c1 | 0.3 | 0.263204 |
# | y.c2 | 144 | 177.834 |
# | theta.a1 | 12 | 95.5863 |
# | theta.a2 | 100 | 28.7539 |
# | theta.b1 | 1550 | 527.686 |
# | theta.b2 | 0.1 | 0.0118941 |
# | theta.c1 | 0.3 | 0.00373795 |
# | theta.c2 | 144 | 113.95 |
# 
# | | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth heading (deg) |
# |---|---:|---:|---:|---:|---:|
# | start, training set | 60.5280 | 47.9430 | 586.078 | 46.166 | 28.112 |
# | tuned, training set | 31.6639 | 23.1817 | 579.829 | 35.150 | 28.847 |
# | start, held-out seeds | 58.2302 | 46.4893 | 594.342 | 46.659 | 30.099 |
# | tuned, held-out seeds | 32.2171 | 23.4161 | 581.345 | 36.420 | 30.087 |
# 
# Tuned, each held-out case. Costed: the errors of the estimate (reference - estimate, what the controller answers for); beside them the errors against the simulated robot's ground truth, which add the estimator's own (a wrong radius, slip). A case that starts off the path is costed from 5 s on.
# 
# | case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) | truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | saturated periods (%) |
# |---|---:|---:|---:|---:|---:|---:|---:|---:|
# | nominal | 0.085 | 0.186 | 0.172 | 2.638 | 2.638 | 0.937 | 0.090 | 0.0 |
# | motor lag 30 ms | 0.113 | 0.234 | 0.234 | 2.837 | 2.837 | 1.005 | 0.095 | 0.0 |
# | motor lag 80 ms | 0.247 | 0.443 | 0.443 | 7.808 | 7.808 | 3.694 | 0.394 | 0.0 |
# | motor lag 120 ms | 13.265 | 7.126 | 7.126 | 7.772 | 7.772 | 2.352 | 2.170 | 50.8 |
# | latency 0 periods | 0.095 | 0.220 | 0.220 | 1.932 | 1.932 | 1.361 | 0.078 | 0.0 |
# | latency 2 periods | 17.833 | 7.690 | 7.690 | 9.249 | 9.249 | 3.429 | 4.600 | 62.7 |
# | 50 Hz | 16.922 | 6.589 | 6.589 | 8.096 | 8.096 | 3.110 | 4.034 | 62.1 |
# | 200 Hz | 0.095 | 0.192 | 0.174 | 4.993 | 4.993 | 2.105 | 0.168 | 0.0 |
# | start 0.1 m left, +10 deg | 14.316 | 102.341 | 5.396 | 102.342 | 5.536 | 21.178 | 30.087 | 6.9 |
# | start 0.07 m back and right, -10 deg | 13.647 | 99.032 | 4.495 | 99.029 | 4.462 | 18.787 | 10.001 | 6.2 |
# | left wheel +1 % | 0.088 | 0.186 | 0.176 | 281.024 | 281.024 | 155.779 | 9.317 | 0.0 |
# | left -1 %, right +1 % | 0.091 | 0.186 | 0.175 | 581.345 | 581.345 | 320.083 | 20.038 | 0.0 |
# | slip noise 2 % | 0.085 | 0.186 | 0.171 | 44.097 | 44.097 | 29.086 | 1.253 | 0.0 |
# | IMU drift x3 | 0.083 | 0.181 | 0.165 | 7.676 | 7.676 | 2.687 | 0.251 | 0.0 |
# | lag 120 ms, latency 2, 50 Hz | 23.416 | 11.505 | 11.505 | 12.885 | 12.885 | 5.357 | 5.877 | 80.4 |
# | lag 30 ms, latency 0, 200 Hz, start off | 6.755 | 70.711 | 2.279 | 70.711 | 2.407 | 11.775 | 5.593 | 0.0 |
# 
# Stability bound (docs/tuning.md): smallest delay margin 0.5 ms at the longitudinal loop at e = 0.30 m, v_r = 0.05 m/s (bound 50 ms): NOT kept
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
      a1: 36.455121907241818
      a2: 4.0733922314102537
      b1: 33.368761718676133
      b2: 0.11017367647593695
      c1: 1.5989499646542062
      c2: 413.42570809113118
    y:
      a1: 97.847872458933892
      a2: 0.069005198120781486
      b1: 625.71876894734896
      b2: 0.73147006198138753
      c1: 0.2632036705471526
      c2: 177.83434921394075
    theta:
      a1: 95.586275269948644
      a2: 28.753880675330631
      b1: 527.68632228920524
      b2: 0.011894055772680774
      c1: 0.0037379544609532612
      c2: 113.949726848401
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
