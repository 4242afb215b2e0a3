# F_p as a program along the path, then a lift-off: follow_line's 20 N on the face, raised to
# 30 N when the tool has travelled 3 cm and lowered to 25 N at 6 cm, each over a 0.3 s quintic
# ramp, while it moves at 2 cm/s (Coulomb friction, mu = 0.5, as follow_line).
name: follow_line_program
description: follow_line with the force programmed along the path (20 -> 30 N at 3 cm -> 25 N at 6 cm), then lift-off
model:
  mjcf: ../../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
environment:
  friction: 0.5
  friction_model: coulomb   # sticks below mu F_n, slides at mu F_n (as follow_line)
duration: 7.5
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
      force_program:
        - {at: 0.03, magnitude: 30, ramp_time: 0.3}
        - {at: 0.06, magnitude: 25, ramp_time: 0.3}
    # 0.2 s after the line's end the force ramps to 0 over 0.2 s; the tool then leaves the face
    # along its normal at 1 cm/s and stops 1 cm out.
    lift_off: {after: 0.2, ramp_time: 0.2, speed: 0.01, distance: 0.01}
render:
  fps: 30
expect:   # issue 12's flat-face goals at 2 cm/s, against the program; a clean lift-off
  motion_force_error_rms_pct: {max: 1}
  motion_force_error_max_pct: {max: 3}
  motion_path_error_max_m: {max: 0.0001}
  motion_contact_lost_s: {max: 0}
  motion_orientation_error_max_rad: {max: 0.0175}   # 1 deg
  lift_off_release_time_s: {max: 0.25}
  lift_off_slip_max_m: {max: 0.0002}
  lift_off_clearance_m: {min: 0.0095, max: 0.0115}
