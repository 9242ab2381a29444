# The paper's robot, trajectory (Table I) and controller (Table II), on the ideal plant
# at 1 kHz: the set-up of its Simulink simulation. Schema: docs/config.md.
robot:
  wheel_radius_m: 0.0475        # r
  wheel_separation_m: 0.3       # 2 l
  wheel_speed_max_rad_s: 10.0
  wheel_accel_max_rad_s2: 40.0
  encoder_counts_per_rev: 28000 # 500 CPR x 4 edges x 14:1 gearbox

trajectory:
  mode: control_points          # Table I as a control polygon (A13 = A14 is a repeated point)
  degree: 3
  points:
    - [0.0, 0.0]    # A1
    - [0.6, 0.0]    # A2
    - [0.6, 1.0]    # A3
    - [1.2, 1.0]    # A4
    - [1.2, 2.0]    # A5
    - [0.6, 2.0]    # A6
    - [1.2, 3.0]    # A7
    - [-0.6, 3.0]   # A8
    - [-0.6, 2.0]   # A9
    - [-1.2, 2.0]   # A10
    - [-1.2, 1.0]   # A11
    - [-0.6, 1.0]   # A12
    - [-0.6, 0.0]   # A13
    - [-0.6, 0.0]   # A14

profile:
  kind: paper                   # eq. 11-13: uniform in u, peak speed v_max
  v_max_m_s: 0.3

controller:
  kind: variable_pid
  sign: stable
  variable_pid:                 # Table II on every channel
    x:     {a1: 12, a2: 100, b1: 1550, b2: 0.1, c1: 0.3, c2: 144}
    y:     {a1: 12, a2: 100, b1: 1550, b2: 0.1, c1: 0.3, c2: 144}
    theta: {a1: 12, a2: 100, b1: 1550, b2: 0.1, c1: 0.3, c2: 144}

# The control rate, for `ddmr sim` and `ddmr run` alike (Hz).
control_rate_hz: 1000

plant:
  kind: ideal

