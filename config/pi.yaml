# The real robot: Raspberry Pi 4 + Arduino Mega 2560 over USB serial (firmware/), the paper's
# trajectory on the limited profile, the variable PID with the coefficients `ddmr tune`
# found (config/tuned/variable_pid.yaml), DDS telemetry with the ROS 2 topics on.
# Installed as /etc/ddmr/pi.yaml; deploy/ddmr.service runs it. Schema: docs/config.md.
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

run:
  control_priority: 80
  control_cpu: 3          # isolate it: isolcpus=3 nohz_full=3 (docs/realtime.md)
  require_rt: true
  hold_cpu_dma_latency: true
  link_timeout_s: 0.25

hal:
  backend: serial
  serial:
    device: /dev/ddmr-arduino   # deploy/99-ddmr-arduino.rules; or /dev/serial/by-id/usb-Arduino...
    baud: 115200
    hello_timeout_s: 2.5

telemetry:
  dds: true
  domain_id: 0
  robot_id: ddmr-pi
  state_rate_hz: 50
  profile_file: dds/udp.xml
  ros2_compat: true
