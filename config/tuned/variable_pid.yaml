# Written by: ddmr tune --config config/sim.yaml --controller variable_pid --plant realistic --budget 1500 --starts 3 --seed 1
# Cost 47.1964 -> 29.0293 over 6 perturbed plants (docs/tuning.md).
# 
# | coefficient | start | tuned |
# |---|---:|---:|
# | x.a1 | 12 | 11.1948 |
# | x.a2 | 100 | 3.31982 |
# | x.b1 | 1550 | 42.4102 |
# | x.b2 | 0.1 | 0.219024 |
# | x.c1 | 0.3 | 3.04388 |
# | x.c2 | 144 | 54.7243 |
# | y.a1 | 12 | 0.972901 |
# | y.a2 | 100 | 0.118228 |
# | y.b1 | 1550 | 775.458 |
# | y.b2 | 0.1 | 0.591222 |
# | y.c1 | 0.3 | 0.192195 |
# | y.c2 | 144 | 927.392 |
# | theta.a1 | 12 | 46.1589 |
# | theta.a2 | 100 | 11.0951 |
# | theta.b1 | 1550 | 182.437 |
# | theta.b2 | 0.1 | 0.0448235 |
# | theta.c1 | 0.3 | 0.00513614 |
# | theta.c2 | 144 | 65.5029 |
# 
# | | cost | worst e_max (mm) | mean e_rms (mm) | worst heading (deg) |
# |---|---:|---:|---:|---:|
# | start, training plants | 47.1964 | 133.719 | 42.628 | 23.275 |
# | tuned, training plants | 29.0293 | 118.912 | 32.464 | 4.663 |
# | start, held-out plants | 45.4193 | 130.354 | 41.738 | 27.146 |
# | tuned, held-out plants | 28.5576 | 114.485 | 31.942 | 4.530 |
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
  variable_pid:
    x:
      a1: 11.194773196990852
      a2: 3.3198234137768243
      b1: 42.410153671729901
      b2: 0.21902432443946526
      c1: 3.0438836523626125
      c2: 54.724308711923726
    y:
      a1: 0.97290112636417492
      a2: 0.11822841908551278
      b1: 775.45799016707724
      b2: 0.59122193677403689
      c1: 0.19219478666656289
      c2: 927.39188507524375
    theta:
      a1: 46.158897320989176
      a2: 11.095146624057218
      b1: 182.43691099846373
      b2: 0.044823538218441802
      c1: 0.005136142758453731
      c2: 65.502939719371682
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
