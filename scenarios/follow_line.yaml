# Force control with motion (the seed's M mode): the fig. 4 tool presses the workpiece face with
# 20 N along its approach axis a (5 deg off the face normal) and, 0.1 s after the touch, follows a
# 10 cm line across the face at 2 cm/s (0.2 m/s^2) while the force is regulated along a. The
# contact's friction is Coulomb, mu = 0.5: it sticks below mu F_n and slides at mu F_n, as a
# polishing or deburring pass does (see environment below).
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
  # Sticks below mu F_n, slides at mu F_n, and stays closed through stick and slip over
  # 0.5-10 cm/s x mu 0.1-1.0 (docs/notes/coulomb-friction.md). The MJCF's own contact at
  # impratio 0.01 stays viscous instead: 0.33 of mu here.
  friction_model: coulomb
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
      # The landing on the sticking face: with a ramp of 15 ms the push that sinks the tool into
      # the contact shows 1.5x in the force's share along the face (the friction holds it).
      ramp_time: 0.1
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
      start_after: 0.25   # once the force is held
render:
  fps: 30
expect:   # issue 12's flat-face goals at 2 cm/s, and the physics-truth issue's
  motion_force_error_rms_pct: {max: 1}
  motion_force_error_max_pct: {max: 3}
  motion_path_error_max_m: {max: 0.0001}
  motion_contact_lost_s: {max: 0}
  motion_orientation_error_max_rad: {max: 0.0175}   # 1 deg
  contact_motion_force_error_rms_pct: {max: 1}     # the same goals on the ground truth
  contact_motion_force_error_max_pct: {max: 3}
  contact_motion_normal_force_error_rms_pct: {max: 1}   # 0.763% = 1/cos 5 - cos 5: the tilt
  contact_motion_normal_force_error_max_pct: {max: 3}
  motion_friction_ratio: {min: 0.475, max: 0.525}   # within 5% of mu
  force_overshoot_pct: {max: 1}           # the landing on the sticking face (measured 0.31)
  contact_force_overshoot_pct: {max: 1}   # on the truth (0.29)
