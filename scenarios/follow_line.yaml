# Force control with motion (the seed's M mode): the fig. 4 tool presses the workpiece face with
# 20 N along its approach axis a (5 deg off the face normal) and, 0.1 s after the touch, follows a
# 10 cm line across the face at 2 cm/s (0.2 m/s^2) while the force is regulated along a; sliding
# friction mu = 0.5 (see environment below).
name: follow_line
description: Hold 20 N on the face while the tool follows a 10 cm line at 2 cm/s, mu = 0.5
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
environment:
  friction: 0.5
  # MuJoCo 2.2's sliding friction at the cone's limit makes this contact chatter (README): with a
  # friction impedance 100x softer than the normal one the friction stays in its viscous range
  # (6.5 N at 20 N and 2 cm/s, 65% of mu N) and the contact holds.
  impratio: 0.01
duration: 7.0
drives:
  model: dc_motor
initial:
  pose:
    position: [0.5495, -0.05, 0.30]   # 0.5 mm before the face (x = 0.55)
    orientation: {form: rpy, degrees: true, values: [0, 85, 0]}
    seed_deg: [-25, -99, 130, -37, 64, -88]
phases:
  - name: follow_line
    controller: force_torque
    feedback: sensor
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 20
      direction: {form: rpy, degrees: true, values: [0, 85, 0], axis: a}
      ramp_time: 0.015
    torque: {magnitude: 0}
    gains:
      force: {ki: 1405}   # as tuned on Fig. 4: ftlab tune scenarios/fig4_force.yaml --loop force
      torque: {ki: 0}
      translational_damping: 200
      rotational_damping: 5
      orientation_stiffness: 500
    motion:
      path:
        - line: [0, 0.10, 0]
      speed: 0.02
      acceleration: 0.2
      start_after: 0.1
render:
  fps: 30
expect:   # issue 12's flat-face goals at 2 cm/s
  motion_force_error_rms_pct: {max: 1}
  motion_force_error_max_pct: {max: 3}
  motion_path_error_max_m: {max: 0.0001}
  motion_contact_lost_s: {max: 0}
  motion_orientation_error_max_rad: {max: 0.0175}   # 1 deg
  contact_motion_force_error_rms_pct: {max: 1}     # the same goals on the ground truth
  contact_motion_force_error_max_pct: {max: 3}
  contact_motion_normal_force_error_rms_pct: {max: 1}   # 0.763% = 1/cos 5 - cos 5: the tilt
  contact_motion_normal_force_error_max_pct: {max: 3}
