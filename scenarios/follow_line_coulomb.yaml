# follow_line with Coulomb friction: the same 20 N along a and 10 cm line at 2 cm/s, on a contact
# that sticks below mu F_n and slides at mu F_n (mu = 0.5), instead of follow_line's viscous
# friction (impratio 0.01 alone realises 0.33 of mu there). A polishing or deburring pass slides
# at mu; this is the setting that shows it in MuJoCo 2.2.2 (docs/notes/coulomb-friction.md).
name: follow_line_coulomb
description: Hold 20 N on the face while the tool slides 10 cm at 2 cm/s with Coulomb friction, mu = 0.5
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
  # Coulomb friction: the main solve's friction kept weak (impratio 0.01) so that it does not
  # pump the normal force, then MuJoCo's noslip post-solve makes it stick and slide at mu (it
  # acts on condim-3 contacts only in MuJoCo 2.2.2); a contact whose impedance starts at 0.5 at
  # zero penetration (solimp d0; the MJCF's 0.95) stays closed through the stick-slip
  # transitions. It holds over 0.5-10 cm/s x mu 0.1-1.0 on the face (the friction note).
  impratio: 0.01
  noslip_iterations: 10
  condim: 3
  contact_solimp: [0.5, 0.99, 0.002]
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
expect:   # the physics-truth issue's goals at 2 cm/s, mu 0.5, on the ground truth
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
